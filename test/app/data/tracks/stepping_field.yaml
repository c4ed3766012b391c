# Test track: a random stepping field of 0.2 m blocks, 0 to 6 cm high, straight ahead; for the
# EDR reflex test (roll/pitch with and without reflexes).
name: stepping_field_test
description: "Random stepping field, 0.2 m cells, heights 0-0.06 m"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-2, 8], y: [-3, 3]}
path: [[0, 0], [6, 0]]
elements:
  - {type: stepping_field, center: [2.6, 0], cells: [16, 10], cell_size: 0.2, heights: [0.0, 0.06], seed: 7}
