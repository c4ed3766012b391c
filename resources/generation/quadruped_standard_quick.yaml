# The quadruped's quick standard grid (`ebba kb standard --scale quick`): four of Table 7.1's
# parameters, 2 values each (the body at 0.30 m, below Table 7.1's range, as the obstacle
# courses need), and the body level or pitched nose-up by 0.2 rad as quadruped_ridge.yaml
# carries it over the ridge of inclined bricks (32 behaviors); 10 % noise, the others from
# quadruped_obstacle_base.yaml (the DRC presets' posture). Without the pitch the grid has no
# behavior for the ridge's rise, and the operator's ridge case alone, merged with two level
# ones, pitches the body by a third of it (README: the quadruped on drc);
# the full scale uses quadruped_walk_grid.yaml (Table 7.1, 3^8 behaviors, thesis-sized).
description: quadruped cycle time, gait, foot lift, body height and pitch (quick standard)
parameters:
  t_cycle: {values: [3.0, 5.0]}
  phase_shift: {values: [0.6, 1.0]}
  step_length_z: {values: [0.08, 0.14]}
  body_shift_z: {values: [0.3, 0.4]}
  body_rot_pitch: {values: [0.0, -0.2]}
noise: 0.1
base: quadruped_obstacle_base.yaml
# 24 s: with the lift guard the recipe's pairs walk with, a 5 s cycle's lifts wait for the
# COM, and 16 s left a third of the pairs without a cycle after the warm-up.
evaluation_s: 24
warmup_cycles: 1
