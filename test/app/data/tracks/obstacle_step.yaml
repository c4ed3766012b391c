# Test track for learning (thesis 5.3.4): 1.5 m of flat ground, a 0.08 m step up onto a 1.5 m
# platform, and down again; a straight 5 m path.
name: obstacle_step
description: "A 0.08 m step up and down on a straight path"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-2, 8], y: [-2, 2]}
path: [[0, 0], [5, 0]]
elements:
  - {type: step, start: [2.0, 0], height: 0.08, length: 1.5, width: 1.6}
