# Test track: the ridge of 15 deg inclined bricks of `drc` (resources/tracks/drc.yaml) alone, as
# there: two rows of 0.39 m bricks rising from a 0.1 m edge to 0.3 m, two falling to 0.1 m, then
# the 0.1 m drop; 1.56 m wide. A straight path from 0.3 m before the ridge to 1.5 m behind it.
name: drc_ridge
description: "The DRC track's ridge of inclined bricks"
start: {x: 8.7, y: 0, yaw_deg: 0}
bounds: {x: [7, 13.5], y: [-2, 2]}
path:
  - [8.7, 0]
  - [12, 0]
elements:
  - {type: stepping_field, name: inclined bricks up, center: [9.3767, 0], cells: [2, 4],
     cell_size: 0.39, height: 0.1, incline_deg: 15}
  - {type: stepping_field, name: inclined bricks down, center: [10.1301, 0], cells: [2, 4],
     cell_size: 0.39, height: 0.1, incline_deg: -15}
