# Fast tripod for the hexapod on even ground: the default tripod with a short 1.2 s cycle
# (about 0.15 m/s).
# Use: ebba walk --robot hexapod --track flat --velocity 0.15,0,0 --behavior resources/behaviors/hexapod_fast.yaml ...
phase_shift: 0.0
t_cycle: 1.2
