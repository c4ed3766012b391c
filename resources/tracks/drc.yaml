# Thesis 4.4.1, Figure 4.4: replica of the 2013 DARPA Robotics Challenge terrain track: a 15 deg
# ramp, a 0.1 m step, and two fields of 0.39 x 0.39 x 0.1 m bricks (cinder blocks), the first
# horizontal, the second with 15 deg inclined bricks (here a ridge: two rows rising, two falling).
# Laid out along +x, 1.56 m wide (4 bricks), a straight path of 12 m.
name: drc
description: >-
  Replica of the 2013 DARPA Robotics Challenge terrain track: 15 deg ramp up and down, a 0.1 m
  step, a field of horizontal 0.39 x 0.39 x 0.1 m bricks and a field of 15 deg inclined bricks.
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 13.5], y: [-2, 2]}
path:
  - [0, 0]
  - [12, 0]
elements:
  # x 1.5 .. 4.5: up 15 deg (top 0.32 m), 0.6 m flat, down 15 deg.
  - {type: ramp, name: ramp, start: [1.5, 0], angle_deg: 15, length: 1.2, width: 1.56,
     plateau: 0.6, descent_angle_deg: 15}
  # x 5.0 .. 6.0: a 0.1 m step up, 1 m deep, and down again.
  - {type: step, name: step, start: [5.0, 0], height: 0.1, length: 1.0, width: 1.56}
  # x 6.8 .. 8.36: 4 x 4 horizontal bricks.
  - {type: stepping_field, name: flat bricks, center: [7.58, 0], cells: [4, 4], cell_size: 0.39,
     height: 0.1}
  # x 9.0 .. 10.51: 15 deg inclined bricks, two rows rising and two falling (a ridge 0.3 m high).
  - {type: stepping_field, name: inclined bricks up, center: [9.3767, 0], cells: [2, 4],
     cell_size: 0.39, height: 0.1, incline_deg: 15}
  - {type: stepping_field, name: inclined bricks down, center: [10.1301, 0], cells: [2, 4],
     cell_size: 0.39, height: 0.1, incline_deg: -15}
scoring:
  accuracy_m: [0.1, 0.5]
  stability_dsa_deg: [30, 0]
