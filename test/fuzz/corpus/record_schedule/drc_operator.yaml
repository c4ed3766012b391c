# A scripted operator on the DRC track (hexapod): follows the path, walks the flat start with
# the default tripod, switches to a higher, slower ripple for the ramp and the step, and tries a
# wider, lower posture on the brick fields. Positions are path arc lengths in metres.
drive: follow-path
max_velocity: 0.1
duration_s: 200
changes:
  - at_s: 0
    behavior: {t_cycle: 2.0}
  - at_path_m: 1.0
    preset: ../behaviors/hexapod_climb.yaml
  - at_path_m: 7.0
    behavior: {step_base_y: 0.9, body_shift_z: 0.22, step_length_z: 0.12}
  - at_path_m: 10.0
    behavior: {t_cycle: 2.2}
