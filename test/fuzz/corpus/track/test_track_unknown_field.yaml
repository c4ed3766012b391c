name: unknown field
start: {x: 0, y: 0}
bounds: {x: [-1, 5], y: [-1, 1]}
path: [[0, 0], [4, 0]]
elements:
  - type: step
    start: [1, 0]
    height: 0.1
    length: 1.0
    width: 1.0
    hieght_offset: 0.2
