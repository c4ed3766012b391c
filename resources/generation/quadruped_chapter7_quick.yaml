# Chapter 7's knowledge base at a quick size (CSA_Full was the quadruped on flat ground over
# Table 7.1's parameters): step length, cycle time and gait, 3 values each, with two body
# heights, on `flat.yaml`: 54 behaviors, about 3 CPU-minutes. The step lengths are parameters
# here (no `velocity`), so the experiences cover walking from about 0.01 to 0.13 m/s.
#   ebba kb generate --robot quadruped --grid resources/generation/quadruped_chapter7_quick.yaml \
#     --scenarios resources/generation/flat.yaml --library ch7.ebba --jobs 2
description: quadruped step length, cycle time, gait and body height on flat ground (chapter 7)
parameters:
  step_length_x: {values: [0.05, 0.12, 0.2]}
  t_cycle: {values: [2.0, 3.5, 5.0]}
  phase_shift: {values: [0.2, 0.6, 1.0]}   # 0.2: trot, 1.0: walk
  body_shift_z: {values: [0.4, 0.44]}
noise: 0.1
base: quadruped_walk_base.yaml
evaluation_s: 20
warmup_cycles: 1
