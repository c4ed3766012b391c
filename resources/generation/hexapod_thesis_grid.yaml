# A thesis-sized hexapod generation (the size of CSA_Full, 43,000 experiences, thesis 4.4.2 and
# Table 4.1): the four parameters of hexapod_grid.yaml at 5 values each (625 behaviors), 10%
# noise, 0.08 m/s forward, 20 s per pair. Over the 11 scenes of hexapod_thesis_scenes.yaml: 6875
# pairs, about 47,000 experiences (6.9 per pair), about 3.9 CPU-hours (2.0 CPU-s per pair);
# meant for `kb generate --slurm`.
description: hexapod timing, foot lift, posture and stance width, 5 values each, at 0.08 m/s
parameters:
  t_cycle: {range: [1.5, 3.0], values: 5}
  step_length_z: {range: [0.05, 0.12], values: 5}
  body_shift_z: {range: [0.18, 0.26], values: 5}
  step_base_y: {range: [0.7, 0.95], values: 5}
noise: 0.1
base: default
velocity: [0.08, 0, 0]   # vx (m/s), vy (m/s), vrot (deg/s)
evaluation_s: 20
warmup_cycles: 1
