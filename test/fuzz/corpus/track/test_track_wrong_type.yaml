name: wrong type
start: {x: 0, y: 0}
bounds: {x: [-1, 5], y: [-1, 1]}
path: [[0, 0], [4, 0]]
elements:
  - type: stairs
    start: [1, 0]
    count: 3
    rise: high
    run: 0.3
    width: 1.0
