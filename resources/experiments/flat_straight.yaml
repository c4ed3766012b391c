# Chapter 7's ground (thesis 7.1): rigid flat ground with room for the velocity profile's 9 m
# ideal end point and more (`flat` ends at x = 7 m, where leaving the bounds would set the robot
# back); the path runs straight along +x.
name: flat_straight
description: "Flat ground, 14 m along +x (thesis 7.1's velocity profile)"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-2, 16], y: [-5, 5]}
path: [[0, 0], [14, 0]]
ground: {mu: 1.0}
elements: []
scoring:
  accuracy_m: [0.1, 0.5]
  stability_dsa_deg: [30, 0]
