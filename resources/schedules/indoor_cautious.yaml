# A cautious, high-stepping scripted operator on the indoor course (hexapod): the climbing
# behavior from the start, with the highest steps (0.2 m), the 3 s cycle over every obstacle,
# and a slower walk (0.06 m/s). Path positions (arc length, m) of the course: ramp 20/35 at
# 1.0-3.1, boards and pallets 4.0-7.0, step 7.2-8.0, left turn at 9.0, stepping field 10.5-12.0,
# ramp 35/20 13.0-14.8, end 15.8.
drive: follow-path
max_velocity: 0.06
duration_s: 900
changes:
  - at_s: 0
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 0.4    # the 20 deg ramp and its 35 deg descent: highest steps
    behavior: {step_length_z: 0.2}
  - at_path_m: 2.3    # on the plateau before the 35 deg descent: the body 3 cm back
    behavior: {body_shift_x: -0.03}
  - at_path_m: 3.3    # boards, pallets and the step: high steps
    behavior: {step_length_z: 0.18, body_shift_x: 0.0}
  - at_path_m: 8.4    # flat ground and the turn: lower steps
    behavior: {step_length_z: 0.12}
  - at_path_m: 10.0   # the random stepping field: highest steps
    behavior: {step_length_z: 0.2}
  - at_path_m: 12.4   # the 35 deg ramp with its 20 deg descent
    behavior: {step_length_z: 0.2}
