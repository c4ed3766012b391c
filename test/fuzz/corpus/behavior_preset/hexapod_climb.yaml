# Hand-chosen climbing behavior for the hexapod (DRC track: 15 deg ramp, 0.1 m step, brick
# fields). Compared with the default tripod: a higher step (0.14 m) so the feet clear the 0.1 m
# step edge, the body 2 cm higher for clearance over the edge, a ripple gait (phase_shift 0.5)
# with shorter swings so that four legs always stand, and a slower cycle.
# Use: ebba walk --robot hexapod --track drc --behavior resources/behaviors/hexapod_climb.yaml ...
step_length_z: 0.14
body_shift_z: 0.24
phase_shift: 0.5
t_cycle: 2.5
t_lift: 0.06
t_shift: 0.18
t_down: 0.06
