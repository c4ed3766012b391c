name: unknown type
start: {x: 0, y: 0}
bounds: {x: [-1, 5], y: [-1, 1]}
path: [[0, 0], [4, 0]]
elements:
  - type: box
    center: [1, 0, 0.05]
    size: [0.2, 0.2, 0.1]
  - type: trampoline
    center: [2, 0]
