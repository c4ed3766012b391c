# Climbing behavior for the quadruped on the DRC track (15 deg ramp up and down, a 0.1 m step,
# fields of 0.1 m bricks). Compared with the default single-leg walk:
# - the body low (body_shift_z 0.30 of 0.30 .. 0.44) and the feet closer together along the
#   body (step_base_x 0.5 of 0.5 .. 0.6): the legs (0.44 m from hip to foot centre) keep room
#   to stretch down a step and to crouch onto one; at the default height the knees work near
#   their stretched end, where the rear legs on the ramp could not reach the ground and the
#   robot slid on two feet;
# - the body at its rearmost shift (body_shift_x -0.06): on the ramp the stability controller
#   shifts it uphill by itself (3.3.3), and with the default shift the rear legs end up out of
#   reach behind it;
# - steps of 0.14 m for the 0.1 m step and bricks, and a wider stance (step_base_y 0.42 of at
#   most 0.45) against tipping sideways.
# For the inclined bricks' ridge use quadruped_ridge.yaml.
# Use: ebba walk --robot quadruped --track drc --follow-path --behavior
#      resources/behaviors/quadruped_drc.yaml --duration 900
# The body level (body_rot_pitch 0, as the default), named so that switching to this preset
# from quadruped_ridge.yaml levels it again.
step_length_z: 0.14
body_shift_z: 0.30
body_shift_x: -0.06
body_rot_pitch: 0.0
step_base_x: 0.5
step_base_y: 0.42
