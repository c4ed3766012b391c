# The part of the indoor course that thesis 5.3.3 (fig 5.7a) evaluates prioritizations on: the
# random stepping field and the ramp with its 35 deg incline, laid out as on `indoor`
# (resources/tracks/indoor.yaml, after its left turn) and walked along +x: 1.5 m of flat
# ground, the 5 x 4 field of 0.3 m blocks 2 - 10 cm high (x 1.5 .. 3.0), 1 m of flat ground,
# up 35 deg to 0.28 m, 0.6 m flat, down 20 deg (x 4.0 .. 5.77), and 1 m beyond.
name: indoor_field_ramp
description: "The indoor course's random stepping field and 35/20 deg ramp (thesis fig 5.7a)"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 8], y: [-2, 2]}
path: [[0, 0], [6.8, 0]]
elements:
  - {type: stepping_field, name: random stepping field, center: [2.25, 0], yaw_deg: 0,
     cells: [5, 4], cell_size: 0.3, heights: [0.02, 0.1], seed: 7}
  - {type: ramp, name: ramp 35/20, start: [4.0, 0], angle_deg: 35, length: 0.4, width: 1.4,
     plateau: 0.6, descent_angle_deg: 20}
scoring:
  accuracy_m: [0.1, 0.5]
  stability_dsa_deg: [30, 0]
