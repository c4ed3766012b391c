# Climbing behavior for the hexapod on the indoor course (ramps of 20 and 35 deg up and down,
# euro-pallets over boards, a 0.08 m step, a random stepping field of 2-10 cm blocks).
# Compared with the default tripod:
# - ripple gait (phase_shift 0.5) with short swings (0.3 of the cycle): four or five legs stand
#   at any time, so a foot that slips on a 35 deg incline never leaves the body on a tripod;
# - a slow 3 s cycle: the EDR reflexes (3.3.4) have time to stretch a leg down a 35 deg
#   descent (up to 0.2 m) before the body moves over the edge, and the body does not lurch over
#   the crests (with 2.5 s it tipped forward over the crest of the 35/20 deg ramp);
# - steps of 0.18 m (limit 0.2) and the body 3 cm higher (0.25 m): the feet clear the crest of
#   the 35 deg ramp (0.28 m high over 0.4 m) and the pallet edges, the belly clears the crest;
# - a wider stance (step_base_y 0.95 of at most 1.0): a larger support polygon across, against
#   tipping sideways on the slopes and the blocks.
# The uphill body shift on the ramps is the stability controller's own (3.3.3), not a preset.
# Use: ebba walk --robot hexapod --track indoor --follow-path --behavior
#      resources/behaviors/hexapod_indoor.yaml --duration 900
step_length_z: 0.18
body_shift_z: 0.25
step_base_y: 0.95
phase_shift: 0.5
t_cycle: 3.0
t_lift: 0.06
t_shift: 0.18
t_down: 0.06
