# Default scenario (scripts/demo): regular 0.2 m / 8 s heave at the crane tip, the rig case of the
# paper, compensated by the state-constrained VS controller (true heave, no MRU delay).
model: ../ahc_scene.xml
duration: 60
sea:
  kind: regular
  amplitude: 0.2
  period: 8
  ramp: 10
controller:
  kind: vs
render:
  enabled: true
  fps: 10
  width: 640
  height: 360
  camera: overview
