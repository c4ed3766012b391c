# A scripted operator on the indoor course (hexapod) who picks one all-round behavior and keeps
# it: the ripple climbing gait of resources/behaviors/hexapod_climb.yaml (four feet always
# stand, 0.14 m steps, 2.5 s cycle) from start to end at 0.07 m/s, the style of an operator who
# never tunes (5.3.2's operators study).
drive: follow-path
max_velocity: 0.07
duration_s: 900
changes:
  - at_s: 0
    preset: ../behaviors/hexapod_climb.yaml
