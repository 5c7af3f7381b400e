# A lift through the splash zone: the 4 t subsea module (2 x 2 x 1.2 m, 0.6 m^3, in sea water:
# ahc.water) hangs with its bottom 3 m above mean sea level on 12.84 m of rope; from t = 20 s the
# winch lowers it at 0.5 m/s until its top is 5 m under water, in a JONSWAP sea (Hs 2 m, Tp 8 s),
# compensated. Frames from the camera just above the surface. `ahc study splash-zone` runs this
# lift at Hs 1, 2 and 3 m, on and off, beside the DNV-RP-H103 hand calculation.
model: ../deep_scene.xml
duration: 50
settle: 20
rope:
  length: 12.84
  segments: 20
winch:
  speed: 0.5
  start: 20
  stop_length: 22.04
sea:
  kind: irregular
  hs: 2
  tp: 8
controller:
  kind: vs
render:
  enabled: true
  fps: 5
  camera: splash
