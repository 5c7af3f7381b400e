# The same MRU (0.5 s delay, 2 mm noise) with the prediction off: the controller tracks the delayed,
# filtered heave. Compare with mru.yaml to see what the delay costs (about 80 mm of payload peak
# residual against 3 mm with prediction). Metrics start after the 2-minute lock-on.
model: ../ahc_scene.xml
duration: 300
settle: 150
sea:
  kind: regular
  amplitude: 0.2
  period: 8
controller:
  kind: vs
  prediction: off
mru:
  delay: 0.5
  noise: 0.002
render:
  enabled: false
