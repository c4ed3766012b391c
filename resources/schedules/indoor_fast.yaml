# A fast scripted operator on the indoor course (hexapod): the default tripod (0.1 m/s) on
# every flat stretch, the climbing behavior only where an obstacle is under the robot, and back
# to the tripod as soon as it is past. Path positions as in indoor_cautious.yaml.
drive: follow-path
max_velocity: 0.1
duration_s: 900
changes:
  - at_s: 0           # default tripod
    behavior: {t_cycle: 2.0}
  - at_path_m: 0.4    # the 20/35 deg ramp, the boards and pallets and the step
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 2.3    # on the plateau before the 35 deg descent: the body 3 cm back
    behavior: {body_shift_x: -0.03}
  - at_path_m: 3.3    # down the descent: the body centred again
    behavior: {body_shift_x: 0.0}
  - at_path_m: 8.4    # past the step: the tripod again, through the turn
    behavior: {phase_shift: 0.0, t_cycle: 2.0, t_lift: 0.1, t_shift: 0.3, t_down: 0.1,
               step_length_z: 0.08, body_shift_z: 0.22, step_base_y: 0.82}
  - at_path_m: 9.9    # the stepping field and the 35/20 deg ramp
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 15.2   # past the ramp
    behavior: {phase_shift: 0.0, t_cycle: 2.0, t_lift: 0.1, t_shift: 0.3, t_down: 0.1,
               step_length_z: 0.08, body_shift_z: 0.22, step_base_y: 0.82}
