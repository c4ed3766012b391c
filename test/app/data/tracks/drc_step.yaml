# Test track: the 0.1 m step of `drc` (resources/tracks/drc.yaml) alone, 1 m deep and 1.56 m
# wide as there; a straight 1.9 m path from just before it over it and down again.
name: drc_step
description: "The DRC track's 0.1 m step up and down"
start: {x: 0, y: 0, yaw_deg: 0}
bounds: {x: [-1.5, 4], y: [-2, 2]}
path: [[0, 0], [1.9, 0]]
elements:
  - {type: step, name: step, start: [0.4, 0], height: 0.1, length: 1.0, width: 1.56}
