# An MRU that integrates its vertical acceleration twice through a 100 s high-pass (against drift),
# then reports with a 0.5 s delay and 2 mm noise. SMOPA predicts what the MRU reports, so the
# high-pass phase lead stays on the payload (about 23 mm at 0.2 m / 8 s). Try
# --set mru.highpass_period=300 to see it shrink.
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
  kind: accelerometer
  highpass_period: 100
render:
  enabled: false
