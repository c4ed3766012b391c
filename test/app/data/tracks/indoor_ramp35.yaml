# Test track: the last obstacle of `indoor` (resources/tracks/indoor.yaml) alone, laid along +x:
# up 35 deg to 0.28 m, 0.6 m flat, down 20 deg; a straight 2.9 m path from 0.6 m before it to
# 0.5 m after it, to keep the test short.
name: indoor_ramp35
description: "The indoor course's 35 deg ramp with its 20 deg descent"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 5], y: [-2, 2]}
path: [[0, 0], [2.9, 0]]
elements:
  - {type: ramp, name: ramp 35/20, start: [0.6, 0], angle_deg: 35, length: 0.4, width: 1.4,
     plateau: 0.6, descent_angle_deg: 20}
