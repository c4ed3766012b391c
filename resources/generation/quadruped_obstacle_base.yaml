# The fixed parameters of quadruped_standard_quick.yaml: a forward step (so that every generated
# behavior walks) in the posture the DRC presets climb with (resources/behaviors/quadruped_drc.yaml:
# the body at its rearmost shift, the feet closer together along the body, a wide stance). With
# the default posture (body_shift_x -0.03, step_base_x 0.55, step_base_y 0.36) the grid's
# behaviors rank first on descents and tip over sideways on the DRC track's 15 deg ramp.
step_length_x: 0.1
body_shift_x: -0.06
step_base_x: 0.5
step_base_y: 0.42
