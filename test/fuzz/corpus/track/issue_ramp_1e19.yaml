name: r
start: {x: 0, y: 0}
bounds: {x: [-1, 20], y: [-5, 5]}
path: [[0, 0], [10, 0]]
elements:
  - {type: ramp, start: [1, 0], angle_deg: 10, length: 1e19, width: 2}
