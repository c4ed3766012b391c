# A cautious, high-stepping scripted operator on the outdoor course (hexapod): the climbing
# behavior from the start, the highest steps (0.2 m), the 3 s cycle over every obstacle, and a
# slower walk (0.06 m/s). Path positions (arc length, m) of the course: rails at 1.5 and 2.9,
# left turn at 4.5, gravel 5.8-8.2, turn at 9.5, stones 10.6-12.2, bridge 13.0-18.0, hill
# 18.5-22.5 with the right turn at 20.5 on its top, stairs 22.8-25.5, end 26.0.
drive: follow-path
max_velocity: 0.06
duration_s: 900
changes:
  - at_s: 0
    preset: ../behaviors/hexapod_indoor.yaml
  - at_path_m: 1.0    # the rails
    behavior: {step_length_z: 0.2}
  - at_path_m: 3.4    # past the rails, the turn and the gravel: lower steps
    behavior: {step_length_z: 0.14}
  - at_path_m: 10.1   # stones, bridge, hill and stairs: highest steps
    behavior: {step_length_z: 0.2}
