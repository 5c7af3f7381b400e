# Open-loop valve, no controller: a slow square command larger than the stroke allows drives the
# rod from stop to stop. Shows what the end stops do and that endstop_hits counts each episode.
model: ../ahc_scene.xml
duration: 20
settle: 0
sea:
  kind: regular
  amplitude: 0.2
  period: 8
controller:
  kind: off
valve:
  kind: square
  amplitude: 0.6
  frequency: 0.125
render:
  enabled: true
  fps: 5
  camera: closeup
