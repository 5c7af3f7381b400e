# Operability of the 4 t lift under compensation: JONSWAP seas over a 6 x 6 Hs x Tp grid, 10
# minutes each, the default controller. Run: ahc campaign models/campaigns/operability.yaml
# --out out/operability --jobs 2
base:
  scenario: ../scenarios/jonswap_overrange.yaml
  duration: 600
  settle: 60
sweep:
  grid:
    sea.hs: [0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    sea.tp: [5, 6, 7, 8, 10, 12]
criteria:
  heave: payload_heave_peak <= 1.0
  endstops: endstop_hits == 0
  bounds: time_beyond_position_bound <= 0
  overload: overload_events == 0
plot:
  x: sea.tp
  y: sea.hs
  metric: heave_reduction
