# A balanced scripted operator on the indoor course (hexapod): the tripod on the flat stretches,
# a medium ripple (steps of 0.14 m, 2.5 s cycle) for the small obstacles (pallets over boards,
# the step, the stepping field) and the full climbing behavior for the steep ramps. Path
# positions as in indoor_cautious.yaml.
drive: follow-path
max_velocity: 0.08
duration_s: 900
changes:
  - at_s: 0           # default tripod
    behavior: {t_cycle: 2.0}
  - at_path_m: 0.4    # the 20 deg ramp with its 35 deg descent
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 2.3    # on the plateau before the 35 deg descent: the body 3 cm back
    behavior: {body_shift_x: -0.03}
  - at_path_m: 3.3    # boards, pallets and the 0.08 m step: a medium ripple
    behavior: {step_length_z: 0.14, body_shift_z: 0.24, t_cycle: 2.5, body_shift_x: 0.0}
  - at_path_m: 8.4    # flat ground and the turn: the tripod
    behavior: {phase_shift: 0.0, t_cycle: 2.0, t_lift: 0.1, t_shift: 0.3, t_down: 0.1,
               step_length_z: 0.08, body_shift_z: 0.22, step_base_y: 0.82}
  - at_path_m: 9.9    # the stepping field: the medium ripple
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 10.0
    behavior: {step_length_z: 0.14, body_shift_z: 0.24, t_cycle: 2.5}
  - at_path_m: 12.4   # the 35 deg ramp with its 20 deg descent: the full climbing behavior
    preset: ../behaviors/hexapod_indoor.yaml
