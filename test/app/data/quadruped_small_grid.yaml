# A small quadruped grid for the model-based test: cycle time, gait and step length.
description: t_cycle x phase_shift x step_length_x on flat ground
parameters:
  t_cycle: {values: [2.0, 3.0, 4.0]}
  phase_shift: {values: [0.6, 1.0]}
  step_length_x: {values: [0.05, 0.1, 0.15]}
evaluation_s: 14
warmup_cycles: 0
