# Over range: 0.4 m regular heave needs +-0.2 m of stroke, the bounds allow +-0.12 m. The VS
# controller rides the position and velocity bounds and resumes tracking; run it again with
# --set controller.kind=backstepping to see the rod hit its end stops.
model: ../ahc_scene.xml
duration: 40
settle: 10
sea:
  kind: regular
  amplitude: 0.4
  period: 8
controller:
  kind: vs
render:
  enabled: true
  fps: 5
  camera: closeup
