# Trot for the quadruped: diagonal legs nearly together (phase_shift 0.2, thesis 3.3.2), a short
# swing (0.2 of the cycle) so that all four feet stand twice per cycle and the stability
# controller can re-centre the body, and the fastest cycle of Table 7.1 (2 s).
# Use: ebba walk --robot quadruped --track flat --behavior resources/behaviors/quadruped_trot.yaml ...
phase_shift: 0.2
t_cycle: 2.0
t_lift: 0.04
t_shift: 0.12
t_down: 0.04
