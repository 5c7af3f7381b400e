# Deep water: the 4 t payload on 1000 m of 25 mm wire rope with mass (2.6 t of rope, the
# fundamental axial period 2.2 s), compensated on a regular 0.2 m / 8 s sea. Try
# --set rope.length=2000, or pay out with --set winch.speed=0.5 --set winch.stop_length=1050.
model: ../deep_scene.xml
duration: 200
settle: 60
rope:
  length: 1000
sea:
  kind: regular
  amplitude: 0.2
  period: 8
controller:
  kind: vs
render:
  enabled: true
  fps: 5
  camera: deep
