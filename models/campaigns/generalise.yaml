# The promise on every sea of its kind (issue #32): the rig through the MRU (0.5 s delay, 2 mm
# noise, SMOPA; models/scenarios/mru.yaml) on 210 random seas, 10 minutes each, scored against
# the offline optimum of each run's own heave (metrics.ideal: ideal_ratio). Six families, each on
# the same 35 random draws of Hs 0.3-3 m, Tp 4-16 s and a seed (a paired design): JONSWAP at
# gamma 1, 3.3 and 7, Torsethaugen two-peak seas (DNV-RP-C205 3.5.7), Ochi-Hubble (a wind term
# at Tp under a 14 s swell of 1 m) and a JONSWAP wind sea under a 13 s swell of 0.8 m. Run:
#   ahc campaign models/campaigns/generalise.yaml --out out/generalise --jobs 2
# campaign.json's extremes.ideal_ratio holds its 5th percentile, median and worst case.
base:
  scenario: ../scenarios/mru.yaml
  duration: 600
  settle: 150
  sea.kind: irregular
  metrics.ideal: on
sweep:
  list:
    - {sea.spectrum: jonswap, sea.gamma: 1}
    - {sea.spectrum: jonswap, sea.gamma: 3.3}
    - {sea.spectrum: jonswap, sea.gamma: 7}
    - {sea.spectrum: torsethaugen}
    - {sea.spectrum: ochi_hubble, sea.lambda: 1.5, sea.swell_hs: 1.0, sea.swell_tp: 14,
       sea.swell_lambda: 4}
    - {sea.spectrum: jonswap, sea.gamma: 3.3, sea.swell_hs: 0.8, sea.swell_tp: 13}
  random:
    count: 35
    seed: 32
    ranges:
      sea.hs: [0.3, 3.0]
      sea.tp: [4, 16]
      sea.seed: [1, 1000000]
criteria:
  endstops: endstop_hits == 0
  stroke: time_beyond_position_bound <= 0
  speed: time_beyond_velocity_bound <= 0
  ideal: ideal_ratio >= 0.65
plot:
  x: sea.tp
  y: sea.hs
  metric: ideal_ratio
