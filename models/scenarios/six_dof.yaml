# The rig in six DOF: beam seas (waves toward 90 deg) of 0.1 m / 14 s through the supply vessel's
# RAOs, so the A-frame's crane tip, 12 m to port, gets much of its heave from roll. The MRU sits
# on deck near midships, 20 m from the crane tip; the controller turns its heave, roll and pitch
# into the crane tip's heave with the lever arm (--set controller.remote_heave=off to see what
# that is worth). Metrics start after the predictor's 2-minute lock-on.
model: ../ahc_scene.xml
duration: 300
settle: 150
vessel:
  motion: six_dof
sea:
  kind: regular
  amplitude: 0.1
  period: 14
  direction: 90
mru:
  delay: 0.5
  noise: 0.002
  angle_noise: 0.0002
  position: [-4.3, 0, 2.8]
render:
  enabled: false
