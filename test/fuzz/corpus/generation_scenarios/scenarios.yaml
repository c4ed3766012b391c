# Procedural scenes for the automated behavior evaluation (thesis 4.4.2): each produces a
# distinct state context Z_s (flat, inclines, an obstacle ahead, roughness). 1 + 3 + 2 + 2 + 1
# = 9 scenes; each is 10 m long ahead of the start and 3 m wide.
description: flat, slopes of 5/10/15 deg, steps of 5/10 cm, rough ground, a block field
length: 10
width: 3
scenarios:
  - {kind: flat}
  - {kind: slope, angles_deg: [5, 10, 15]}
  - {kind: step, heights: [0.05, 0.1]}
  - {kind: rough, amplitude: 0.04, seeds: [1, 2]}
  - {kind: blocks, heights: [0.02, 0.08], seeds: [1]}
