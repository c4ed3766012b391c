name: bad csv
start: {x: 0, y: 0}
bounds: {x: [-1, 5], y: [-1, 1]}
path: [[0, 0], [4, 0]]
elements:
  - {type: heightfield, center: [2, 0], size: [1, 1], kind: file, file: heights_bad.csv}
