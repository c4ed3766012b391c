# 14 s of the default tripod along the flat track's path, then a slower cycle.
drive: follow-path
max_velocity: 0.1
duration_s: 14
changes:
  - at_s: 7
    behavior: {t_cycle: 2.5}
