# The quadruped's knowledge-base generation after thesis Table 7.1 (CSA_Walk / CSA_Full, 4.4.2):
# the eight varied parameters, three values each over the table's ranges (clipped to the
# shipped quadruped's limits), +-10% white noise of each range: 3^8 = 6561 behaviors (the
# thesis' CSA_Walk holds 6614). The other parameters come from quadruped_walk_base.yaml.
description: Table 7.1 grid, 3 values per parameter, 10% noise
parameters:
  step_length_z: {range: [0.04, 0.2], values: 3}   # Table 7.1: 0.1 to 0.4 (Charlie's scale)
  turn_rate: {range: [-0.17, 0.17], values: 3}
  t_cycle: {range: [2.0, 8.0], values: 3}
  phase_shift: {range: [0.2, 1.0], values: 3}      # 0.2: trot, 1.0: walk
  step_base_x: {range: [0.5, 0.6], values: 3}
  body_shift_x: {range: [-0.06, 0.0], values: 3}
  body_shift_z: {range: [0.4, 0.44], values: 3}
  com_cpg_scale: {range: [0.0, 0.5], values: 3}
noise: 0.1
base: quadruped_walk_base.yaml
evaluation_s: 20
warmup_cycles: 1
