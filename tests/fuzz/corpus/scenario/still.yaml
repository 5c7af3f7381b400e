# Still sea: the payload hangs at rest; the mean cable tension is its weight.
model: ../ahc_scene.xml
duration: 30
settle: 10
sea:
  kind: regular
  amplitude: 0
render:
  enabled: false
