# The paper's sea-trial measurement: the controller sees an MRU with a 0.5 s delay and 2 mm noise,
# and SMOPA predicts the heave one delay ahead. Run with --set controller.prediction=off to see
# what the delay costs. Metrics start after the predictor's 2-minute lock-on.
model: ../ahc_scene.xml
duration: 300
settle: 150
sea:
  kind: regular
  amplitude: 0.2
  period: 8
controller:
  kind: vs
  prediction: on
mru:
  delay: 0.5
  noise: 0.002
render:
  enabled: false
