description: flat and a 10 deg cross slope
length: 3
width: 2
scenarios:
  - {kind: flat}
  - {kind: cross_slope, angles_deg: [10]}
