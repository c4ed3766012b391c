description: two cycle times at 0.08 m/s
parameters:
  t_cycle: {values: [2.0, 2.5]}
base: default
velocity: [0.08, 0, 0]
evaluation_s: 8
warmup_cycles: 0
