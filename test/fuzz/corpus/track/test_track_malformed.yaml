name: malformed
start: {x: 0, y: 0}
bounds: {x: [-1, 5], y: [-1, 1]}
path: [[0, 0], [4, 0]
elements: []
