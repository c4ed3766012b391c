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
    quick: ../generation/hexapod_standard_quick.yaml   # 32 behaviors x 21 scenes
    full: ../generation/hexapod_grid.yaml              # 162 behaviors x 21 scenes
# Stored in the library for the case-based configurator: s_c = s_a s_z^20 instead of eq. 5.2's
# s_a s_z (README: ebba run, --context-exponent). Measured with the quick base over seeds 1 - 5,
# median overall with 20 against 1: drc 74.3 / 72.0 %, indoor 72.3 / 61.4 % (1 / 2 failures),
# outdoor 70.1 / 68.7 %. The quadruped's base keeps eq. 5.2 (with 20 it fell more on drc).
configurator:
  context_exponent: 20
