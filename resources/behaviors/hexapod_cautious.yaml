# Cautious wave gait for the hexapod: one leg swings at a time (phase_shift 1, thesis 3.3.2),
# five feet always stand, a long 3 s cycle and a low step. Slow (about 0.05 m/s) and stable.
# Use: ebba walk --robot hexapod --track flat --velocity 0.05,0,0 --behavior resources/behaviors/hexapod_cautious.yaml ...
phase_shift: 1.0
t_cycle: 3.0
t_lift: 0.03
t_shift: 0.1
t_down: 0.03
step_length_z: 0.06
