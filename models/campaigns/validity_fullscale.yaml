# Validity over every sea direction (issue #31): the full-scale scene (50 t under the A-frame of a
# 130 m construction vessel, six DOF, the MRU at midships; models/scenarios/fullscale.yaml) in
# 300 random JONSWAP seas: waves toward 0 to 180 deg, Hs 0.3 m to 5 m (its over-range design
# case), Tp 5 to 14 s, a random seed each; 5 minutes each, metrics after the predictor's
# lock-on. Every case must run physical with no end-stop hit within the cylinder's capacity;
# overloads and impacts are named.
# Run: ahc campaign models/campaigns/validity_fullscale.yaml --out out/validity_fullscale --jobs 2
base:
  scenario: ../scenarios/fullscale.yaml
  duration: 300
  settle: 150
  render.enabled: false
sweep:
  random:
    count: 300
    seed: 31
    ranges:
      sea.direction: [0, 180]
      sea.hs: [0.3, 5.0]
      sea.tp: [5, 14]
      sea.seed: [1, 1000000]
criteria:
  endstops: endstop_hits_within_capacity == 0
  overload: overload_events == 0
  impacts: payload_impacts == 0
  slack: slack_events == 0
plot:
  x: sea.direction
  y: sea.hs
  metric: heave_reduction
