# A scripted operator on the DRC track (quadruped): the default single-leg walk on the flat
# start, the DRC climbing behavior (low, short stance, 0.14 m steps) from just before the ramp
# over the ramp, the step and the horizontal bricks, the ridge behavior (the same, pitched
# nose-up) over the inclined bricks, and the climbing behavior again for the last drop. Path
# positions: ramp 1.5-4.5, step 5.0-6.0, bricks 6.8-8.4 and 9.0-10.5, end 12.0.
drive: follow-path
max_velocity: 0.1
duration_s: 900
changes:
  - at_s: 0
    behavior: {t_cycle: 4.0}
  - at_path_m: 1.0
    preset: ../behaviors/quadruped_drc.yaml
  - at_path_m: 8.6
    preset: ../behaviors/quadruped_ridge.yaml
  - at_path_m: 11.0
    preset: ../behaviors/quadruped_drc.yaml
