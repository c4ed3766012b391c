# The quadruped over a ridge of inclined bricks (the DRC track's second brick field: two rows
# rising 15 deg to 0.3 m, two falling). quadruped_drc.yaml with the body pitched nose-up by
# 0.2 rad: with its front feet on the ridge and its rear feet on the ground behind, 0.25 m
# lower, a level body would ask the rear legs for more than their reach; pitched, the rear hips
# come down to the ground and the front hips up. Stepping down a 0.1 m step nose-up, the front
# legs cannot reach: switch back to quadruped_drc.yaml behind the ridge.
# Use: ebba walk --robot quadruped --track drc --follow-path --behavior
#      resources/behaviors/quadruped_ridge.yaml (from the end of the horizontal bricks)
step_length_z: 0.14
body_shift_z: 0.30
body_shift_x: -0.06
body_rot_pitch: -0.2
step_base_x: 0.5
step_base_y: 0.42
