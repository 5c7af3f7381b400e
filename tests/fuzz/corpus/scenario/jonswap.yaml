# Irregular sea: JONSWAP Hs 2 m, Tp 8 s, gamma 3.3, through the supply-vessel heave RAO.
model: ../ahc_scene.xml
duration: 1200
settle: 60
sea:
  kind: irregular
  hs: 2.0
  tp: 8.0
  gamma: 3.3
  seed: 1
render:
  enabled: true
  fps: 5
