# 1000 random over-range irregular seas (the campaign issue's acceptance run): JONSWAP with Hs
# 0.5-3 m, Tp 5-12 s, peak enhancement 1-5 and a random seed, 10 minutes each, the default
# controller. Run: ahc campaign models/campaigns/overrange_random.yaml --out out/overrange --jobs 2
base:
  scenario: ../scenarios/jonswap_overrange.yaml
  duration: 600
  settle: 60
sweep:
  random:
    count: 1000
    seed: 2026
    ranges:
      sea.hs: [0.5, 3.0]
      sea.tp: [5, 12]
      sea.gamma: [1, 5]
      sea.seed: [1, 1000000]
criteria:
  endstops: endstop_hits == 0
  stroke: time_beyond_position_bound <= 0
  speed: time_beyond_velocity_bound <= 0
  overload: overload_events == 0
  slack: slack_events == 0
plot:
  x: sea.tp
  y: sea.hs
  metric: heave_reduction
