# A balanced scripted operator on the outdoor course (hexapod): a medium ripple (steps of
# 0.14 m, 2.5 s cycle) for the rails, the gravel and the stones, the tripod on the flat stretch
# before the bridge, and the full climbing behavior for the bridge, the hill and the stairs.
# Path positions as in outdoor_cautious.yaml.
drive: follow-path
max_velocity: 0.08
duration_s: 900
changes:
  - at_s: 0           # default tripod
    behavior: {t_cycle: 2.0}
  - at_path_m: 1.0    # rails, gravel and stones: the medium ripple
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 1.1
    behavior: {step_length_z: 0.14, body_shift_z: 0.24, t_cycle: 2.5}
  - at_path_m: 12.5   # the bridge, the hill and the stairs: the full climbing behavior
    preset: ../behaviors/hexapod_indoor.yaml
