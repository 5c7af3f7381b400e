# The full-scale compensator (models/ahc_fullscale.xml): 50 t under the side A-frame of a 130 m
# construction vessel in Hs 2.5 m, Tp 9 s, waves toward 120 deg (30 deg off the starboard beam),
# all six motions. The controller sees the crane tip's heave through the MRU at midships (0.5 s
# delay, 2 mm and 0.0002 rad noise) and its lever arm, predicted one delay ahead by SMOPA.
# Metrics start after the predictor's 2-minute lock-on.
model: ../ahc_fullscale.xml
duration: 600
settle: 150
render:
  enabled: true
  fps: 2
  width: 640
  height: 360
  camera: overview
