# Test track: the 15 deg ramp of `drc` (resources/tracks/drc.yaml) alone, as there: up 1.2 m to
# 0.32 m, a 0.6 m plateau, down 1.2 m; 1.56 m wide. A straight path from 0.5 m before the ramp to
# 0.7 m behind it.
name: drc_ramp
description: "The DRC track's ramp"
start: {x: 1.0, y: 0, yaw_deg: 0}
bounds: {x: [-0.5, 7], y: [-2, 2]}
path:
  - [1.0, 0]
  - [5.2, 0]
elements:
  - {type: ramp, name: ramp, start: [1.5, 0], angle_deg: 15, length: 1.2, width: 1.56,
     plateau: 0.6, descent_angle_deg: 15}
