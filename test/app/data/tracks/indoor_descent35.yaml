# Test track: the start of `indoor` (resources/tracks/indoor.yaml) up to its first obstacle: up
# 20 deg to 0.36 m, 0.6 m flat, down 35 deg (x 1.0 .. 3.12), laid out as there; a straight 4.1 m
# path to 1 m past it.
name: indoor_descent35
description: "The indoor course's 20 deg ramp with its 35 deg descent"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 6], y: [-2, 2]}
path: [[0, 0], [4.1, 0]]
elements:
  - {type: ramp, name: ramp 20/35, start: [1.0, 0], angle_deg: 20, length: 1.0, width: 1.4,
     plateau: 0.6, descent_angle_deg: 35}
