# The uncompensated baseline: controller off, valve centred, the rod holds; the payload follows
# the vessel (heave_reduction ~ 0).
model: ../ahc_scene.xml
duration: 60
sea:
  kind: regular
  amplitude: 0.2
  period: 8
controller:
  kind: off
render:
  enabled: false
