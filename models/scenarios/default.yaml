# Default scenario (scripts/demo): regular 0.2 m / 8 s heave at the crane tip, the rig case of the
# paper. The rod is held fixed in this model, so this is the uncompensated baseline.
model: ../ahc_scene.xml
duration: 60
settle: 20
sea:
  kind: regular
  amplitude: 0.2
  period: 8
  ramp: 10
render:
  enabled: true
  fps: 10
  width: 640
  height: 360
  camera: overview
