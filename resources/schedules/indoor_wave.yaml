# A careful scripted operator on the indoor course (hexapod) who walks the whole course in the
# wave gait (one leg swings at a time, resources/behaviors/hexapod_cautious.yaml) and only
# raises the steps and the body from the first obstacle on: the slowest and steadiest of the five
# styles (5.3.2's operators study). Path positions as in indoor_cautious.yaml.
drive: follow-path
max_velocity: 0.05
duration_s: 900
changes:
  - at_s: 0
    preset: ../behaviors/hexapod_cautious.yaml
  - at_path_m: 1.0    # from the first obstacle on: higher steps, the body 2 cm up
    behavior: {step_length_z: 0.12, body_shift_z: 0.24}
