# A scripted operator on the flat track (hexapod): follows the path with the default tripod,
# then tries a slower cycle and a wider stance.
drive: follow-path
max_velocity: 0.1
duration_s: 150
changes:
  - at_path_m: 2.5
    behavior: {t_cycle: 2.4}
  - at_path_m: 5.0
    behavior: {step_base_y: 0.9, t_cycle: 2.0}
