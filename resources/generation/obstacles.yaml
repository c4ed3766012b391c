# The obstacle scenes of the standard knowledge bases (`ebba kb standard`, issue "adaptation
# that pays"): what the indoor, outdoor and DRC courses hold (thesis 4.4.1), one obstacle per
# scene, so that each gives its own state context (3.5). 1 + 7 + 3 + 3 + 2 + 2 + 1 + 2 = 21 scenes.
description: >-
  flat, slopes 5 - 35 deg up, descents 10 - 35 deg, steps 5 - 15 cm, block fields, cross
  slopes, rough, low friction
length: 8
width: 3
scenarios:
  - {kind: flat}
  - {kind: slope, angles_deg: [5, 10, 15, 20, 25, 30, 35]}
  - {kind: descent, angles_deg: [10, 20, 35]}
  - {kind: step, heights: [0.05, 0.1, 0.15]}
  - {kind: blocks, heights: [0.02, 0.1], seeds: [1, 2]}
  - {kind: cross_slope, angles_deg: [10, 20]}
  - {kind: rough, amplitude: 0.05, seeds: [1]}
  - {kind: flat, mu: 0.4}
  - {kind: slope, angles_deg: [10], mu: 0.5}
