# The hexapod's standard knowledge base (`ebba kb standard --robot hexapod`): the scripted
# operators of the thesis' courses (4.4.1) in three styles on the hard ones (cautious and
# high-stepping, fast, balanced), the two operators of 5.3 on flat and drc, and the automated
# evaluation (4.4.2) of a behavior grid over the obstacle scenes those courses hold.
description: hexapod operators on flat, drc, indoor and outdoor, and a grid over obstacle scenes
recordings:
  - {operator: flat_operator, track: flat, schedule: ../schedules/flat_operator.yaml, seed: 1}
  - {operator: drc_operator, track: drc, schedule: ../schedules/drc_operator.yaml, seed: 1}
  - {operator: indoor_cautious, track: indoor, schedule: ../schedules/indoor_cautious.yaml, seed: 1}
  - {operator: indoor_fast, track: indoor, schedule: ../schedules/indoor_fast.yaml, seed: 1}
  - {operator: indoor_balanced, track: indoor, schedule: ../schedules/indoor_balanced.yaml, seed: 1}
  - {operator: outdoor_cautious, track: outdoor, schedule: ../schedules/outdoor_cautious.yaml, seed: 1}
  - {operator: outdoor_fast, track: outdoor, schedule: ../schedules/outdoor_fast.yaml, seed: 1}
  - {operator: outdoor_balanced, track: outdoor, schedule: ../schedules/outdoor_balanced.yaml, seed: 1}
generation:
  scenarios: ../generation/obstacles.yaml
  grid:
    quick: ../generation/hexapod_standard_quick.yaml   # 16 behaviors x 21 scenes
    full: ../generation/hexapod_grid.yaml              # 81 behaviors x 21 scenes
