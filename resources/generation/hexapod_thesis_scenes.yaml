# The scenes of the thesis-sized hexapod generation (hexapod_thesis_grid.yaml): the 9 of
# scenarios.yaml (flat, slopes of 5/10/15 deg, steps of 5/10 cm, rough ground, a block field)
# and, appended so that the first nine keep their pairs, gravel and a 10 deg cross slope:
# 625 behaviors x 11 scenes = 6875 pairs, about 47,000 experiences.
description: scenarios.yaml's nine scenes, gravel and a 10 deg cross slope
length: 10
width: 3
scenarios:
  - {kind: flat}
  - {kind: slope, angles_deg: [5, 10, 15]}
  - {kind: step, heights: [0.05, 0.1]}
  - {kind: rough, amplitude: 0.04, seeds: [1, 2]}
  - {kind: blocks, heights: [0.02, 0.08], seeds: [1]}
  - {kind: gravel, amplitude: 0.03, seeds: [1]}
  - {kind: cross_slope, angles_deg: [10]}
