# The hexapod's quick standard grid (`ebba kb standard --scale quick`): the gait (tripod,
# ripple), the cycle time, the foot lift and the body height, 2 values each (16 combinations),
# 10 % noise, each at 0.08 m/s (the scripted operators' pace) and at 0.15 m/s (the follower's top
# speed, robot.yaml, where the configurators walk): 32 behaviors. The step lengths follow from the
# inverse of eq. 3.9 (at 0.15 m/s and the 3 s cycle up to the 0.25 m limit). What it spans is
# what the scripted operators of the indoor and outdoor courses vary (resources/schedules/).
description: hexapod gait, cycle time, foot lift and body height at 0.08 and 0.15 m/s (quick standard)
parameters:
  phase_shift: {values: [0.0, 0.5]}
  t_cycle: {values: [2.0, 3.0]}
  step_length_z: {values: [0.08, 0.18]}
  body_shift_z: {values: [0.2, 0.25]}
noise: 0.1
base: default
velocity: [[0.08, 0, 0], [0.15, 0, 0]]   # each: vx (m/s), vy (m/s), vrot (deg/s)
evaluation_s: 16
warmup_cycles: 1
