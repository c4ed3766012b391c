# Thesis 4.4.1, Figure 4.5a/c: the DFKI outdoor test track (Robert-Hooke-Str. 5, Bremen):
# railways, gravel and scattered stones, a bridge, a hill and stairs. As in 5.3.1 the path needs
# a left turn (obstacle 2), a turn on top of the hill and then leads over the stairs.
name: outdoor
description: >-
  Outdoor test track: a railway crossing, a left turn into a gravel bed, scattered stones, a
  bridge (12 deg up and down), a hill 0.5 m high with a right turn on its top, and stairs of
  three 0.1 m steps up and down.
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 18.5], y: [-2.5, 7]}
path:
  - [0, 0]
  - [4.5, 0]
  - [4.5, 5]
  - [15.5, 5]
  - [15.5, -0.5]
elements:
  # 1: railway crossing, standard gauge, rails 6 cm above the ground.
  - {type: rails, name: railway, start: [1.5, 0], length: 2.0, count: 2, spacing: 1.435,
     rail_width: 0.07, height: 0.06, orientation: across}
  # 2: after the left turn, a gravel bed 1.6 x 2.4 m of stones ~6 cm across, up to 4 cm high.
  - {type: heightfield, name: gravel, center: [4.5, 2.5], size: [1.6, 2.4], resolution: 0.02,
     kind: gravel, amplitude: 0.04, feature_size: 0.06, seed: 1}
  # 3: scattered stones, x 5.6 .. 7.2.
  - {type: box, name: stone, center: [5.7, 5.2, 0.03], size: [0.22, 0.16, 0.08], yaw_deg: 20,
     roll_deg: 6}
  - {type: box, name: stone, center: [5.9, 4.7, 0.025], size: [0.18, 0.2, 0.06], yaw_deg: -35}
  - {type: box, name: stone, center: [6.2, 5.05, 0.035], size: [0.25, 0.2, 0.08], yaw_deg: 70,
     pitch_deg: 5}
  - {type: box, name: stone, center: [6.45, 5.45, 0.02], size: [0.15, 0.14, 0.05], yaw_deg: 10}
  - {type: box, name: stone, center: [6.6, 4.6, 0.03], size: [0.2, 0.24, 0.07], yaw_deg: -60,
     roll_deg: -4}
  - {type: box, name: stone, center: [6.9, 5.1, 0.025], size: [0.17, 0.17, 0.06], yaw_deg: 45}
  - {type: box, name: stone, center: [7.1, 4.8, 0.02], size: [0.14, 0.18, 0.05], yaw_deg: 5,
     pitch_deg: -5}
  # 4: bridge, x 8.0 .. 13.0: 12 deg up to 0.32 m, a 2 m deck, 12 deg down.
  - {type: ramp, name: bridge, start: [8.0, 5], angle_deg: 12, length: 1.5, width: 1.4,
     plateau: 2.0, descent_angle_deg: 12, color: [0.62, 0.50, 0.38]}
  # 5: hill, x 13.5 .. 17.5, 0.5 m high (slopes up to 17 deg); the path turns right on its top.
  - {type: heightfield, name: hill, center: [15.5, 5], size: [4, 4], resolution: 0.05,
     kind: hill, amplitude: 0.5, sigma: 1.0}
  # 6: stairs beside the hill, y 2.7 .. 0.35 heading -y: three 0.1 m steps up, 0.6 m top, down.
  - {type: stairs, name: stairs, start: [15.5, 2.7], yaw_deg: -90, count: 3, rise: 0.1,
     run: 0.35, width: 1.4, top: 0.6, descend: true}
scoring:
  accuracy_m: [0.1, 0.5]
  stability_dsa_deg: [30, 0]
