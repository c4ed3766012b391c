# The quadruped's quick standard grid (`ebba kb standard --scale quick`): four of Table 7.1's
# parameters, 2 values each (16 behaviors; the body at 0.30 m, below Table 7.1's range, as the
# obstacle courses need), 10 % noise, the others from quadruped_obstacle_base.yaml (the DRC
# presets' posture);
# the full scale uses quadruped_walk_grid.yaml (Table 7.1, 3^8 behaviors, thesis-sized).
description: quadruped cycle time, gait, foot lift and body height (quick standard)
parameters:
  t_cycle: {values: [3.0, 5.0]}
  phase_shift: {values: [0.6, 1.0]}
  step_length_z: {values: [0.08, 0.14]}
  body_shift_z: {values: [0.3, 0.4]}
noise: 0.1
base: quadruped_obstacle_base.yaml
# 24 s: with the lift guard the recipe's pairs walk with, a 5 s cycle's lifts wait for the
# COM, and 16 s left a third of the pairs without a cycle after the warm-up.
evaluation_s: 24
warmup_cycles: 1
