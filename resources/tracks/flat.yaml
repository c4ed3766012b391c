# Thesis 4.4.1: the simplest scene, an empty plane. The path has a 90 deg left turn so that
# turning behaviours are evaluated too.
name: flat
description: >-
  Empty plane for walking in different postures and speeds: 4 m straight along +x, a 90 deg
  left turn, then 3 m along +y.
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-2, 7], y: [-3, 6]}
path:
  - [0, 0]
  - [4, 0]
  - [4, 3]
ground: {mu: 1.0}
elements: []
scoring:
  accuracy_m: [0.1, 0.5]
  stability_dsa_deg: [30, 0]
