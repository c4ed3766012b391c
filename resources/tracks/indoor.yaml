# Thesis 4.4.1, Figure 4.5b/d: the indoor test course of DFKI: adjustable ramps (up to 35 deg),
# euro-pallets (1.2 x 0.8 x 0.144 m, here reached over short boards) and a random stepping field
# as on the modular ASTM-style test course [Dettmann et al., 2016]. An L-shaped path with a
# 90 deg left turn.
name: indoor
description: >-
  Indoor test course: a 20 deg ramp with a 35 deg descent, euro-pallets reached over 13.5 deg
  boards, a left turn, a random stepping field (2-10 cm) and a 35 deg ramp with a 20 deg descent.
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 11], y: [-2, 8]}
path:
  - [0, 0]
  - [9, 0]
  - [9, 6.8]
elements:
  # x 1.0 .. 3.12: up 20 deg to 0.36 m, 0.6 m flat, down 35 deg.
  - {type: ramp, name: ramp 20/35, start: [1.0, 0], angle_deg: 20, length: 1.0, width: 1.4,
     plateau: 0.6, descent_angle_deg: 35}
  # x 4.0 .. 6.4: a board up, two euro-pallets side by side, a board down.
  - {type: ramp, name: board up, start: [4.0, 0], angle_deg: 13.5, length: 0.6, width: 1.6}
  - {type: box, name: euro-pallet left, center: [5.2, 0.4, 0.072], size: [1.2, 0.8, 0.144],
     color: [0.80, 0.66, 0.45]}
  - {type: box, name: euro-pallet right, center: [5.2, -0.4, 0.072], size: [1.2, 0.8, 0.144],
     color: [0.76, 0.62, 0.42]}
  - {type: ramp, name: board down, start: [6.4, 0], yaw_deg: 180, angle_deg: 13.5, length: 0.6,
     width: 1.6}
  # x 7.2 .. 8.0: a 0.08 m step.
  - {type: step, name: step, start: [7.2, 0], height: 0.08, length: 0.8, width: 1.4}
  # After the left turn, y 1.45 .. 2.95: 5 x 4 random blocks of 0.3 m, 2 .. 10 cm high.
  - {type: stepping_field, name: random stepping field, center: [9.0, 2.2], yaw_deg: 90,
     cells: [5, 4], cell_size: 0.3, heights: [0.02, 0.1], seed: 7}
  # y 4.0 .. 5.77: up 35 deg to 0.28 m, 0.6 m flat, down 20 deg.
  - {type: ramp, name: ramp 35/20, start: [9.0, 4.0], yaw_deg: 90, angle_deg: 35, length: 0.4,
     width: 1.4, plateau: 0.6, descent_angle_deg: 20}
scoring:
  accuracy_m: [0.1, 0.5]
  stability_dsa_deg: [30, 0]
