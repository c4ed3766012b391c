# A hexapod (SpaceClimber-like, thesis 4.4) grid: cycle time, foot lift, posture and stance
# width, 3 values each (81 combinations), 10% noise, each at 0.08 m/s and at 0.15 m/s forward
# (the follower's top speed): 162 behaviors; the step lengths follow from the inverse of eq. 3.9
# for each behavior's timing.
description: hexapod timing, foot lift, posture and stance width at 0.08 and 0.15 m/s
parameters:
  t_cycle: {range: [1.5, 3.0], values: 3}
  step_length_z: {range: [0.05, 0.12], values: 3}
  body_shift_z: {range: [0.18, 0.26], values: 3}
  step_base_y: {range: [0.7, 0.95], values: 3}
noise: 0.1
base: default
velocity: [[0.08, 0, 0], [0.15, 0, 0]]   # each: vx (m/s), vy (m/s), vrot (deg/s)
evaluation_s: 20
warmup_cycles: 1
