# Irregular over-range sea (the controller issue's case): JONSWAP Hs 1 m, Tp 7 s, 20 min.
model: ../ahc_scene.xml
duration: 1200
settle: 60
sea:
  kind: irregular
  hs: 1.0
  tp: 7.0
  gamma: 3.3
  seed: 1
controller:
  kind: vs
render:
  enabled: false
