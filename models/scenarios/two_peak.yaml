# Two-peak sea: a swell-dominated Torsethaugen sea, Hs 0.6 m at Tp 13 s with the wind sea its
# shape gives (DNV-RP-C205 3.5.7), through the supply-vessel heave RAO; the controller measures
# through the MRU (0.5 s delay, 2 mm noise) and SMOPA. Metrics after the predictor's lock-on.
model: ../ahc_scene.xml
duration: 600
settle: 150
sea:
  kind: irregular
  spectrum: torsethaugen
  hs: 0.6
  tp: 13.0
  seed: 3
controller:
  kind: vs
  prediction: on
mru:
  delay: 0.5
  noise: 0.002
render:
  enabled: false
