# Validity over every sea direction (issue #31): the rig on the six-DOF supply vessel, through the
# MRU at midships and its lever arm (models/scenarios/six_dof.yaml), in 300 random JONSWAP seas:
# waves toward 0 to 180 deg (following, beam, head), Hs 0.3 m to 3 m (the top of the rig's
# operability grid), Tp 5 to 14 s, a random seed each; 5 minutes each, metrics after the
# predictor's lock-on. Every case must run physical (no case stopped by the monitor) with no
# end-stop hit within the cylinder's capacity; where the sea asks more than the cylinder holds,
# the overloads are named (overload_events, endstop_hits_after_overload), and so are the payload's
# impacts on the vessel. Run:
#   ahc campaign models/campaigns/validity_rig.yaml --out out/validity_rig --jobs 2
base:
  scenario: ../scenarios/six_dof.yaml
  duration: 300
  settle: 150
  sea.kind: irregular
sweep:
  random:
    count: 300
    seed: 31
    ranges:
      sea.direction: [0, 180]
      sea.hs: [0.3, 3.0]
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
