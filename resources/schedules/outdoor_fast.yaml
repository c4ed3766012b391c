# A fast scripted operator on the outdoor course (hexapod): the default tripod (0.1 m/s) on the
# flat stretches and the gravel, the climbing behavior where rails, stones, the bridge, the hill
# and the stairs are under the robot. Path positions as in outdoor_cautious.yaml.
drive: follow-path
max_velocity: 0.1
duration_s: 900
changes:
  - at_s: 0           # default tripod
    behavior: {t_cycle: 2.0}
  - at_path_m: 1.0    # the rails
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 3.4    # the turn and the gravel: the tripod again
    behavior: {phase_shift: 0.0, t_cycle: 2.0, t_lift: 0.1, t_shift: 0.3, t_down: 0.1,
               step_length_z: 0.08, body_shift_z: 0.22, step_base_y: 0.82}
  - at_path_m: 10.1   # stones, bridge, hill and stairs
    preset: ../behaviors/hexapod_indoor.yaml
