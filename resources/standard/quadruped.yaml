# The quadruped's standard knowledge base (`ebba kb standard --robot quadruped`): the scripted
# DRC operator (4.4.1) and the automated evaluation (4.4.2) of Table 7.1's parameters over the
# obstacle scenes; the full scale is Table 7.1's grid (3^8 behaviors, the size of CSA_Walk).
description: quadruped operator on drc and a grid over obstacle scenes
recordings:
  # The operator drives with the quadruped's controller for rough ground (the file says why each
  # value): with the thesis' controller the quadruped tips over on the ridge of inclined bricks
  # and where the ramp's plateau ends.
  - {operator: drc_quadruped, track: drc, schedule: ../schedules/drc_quadruped.yaml, seed: 1,
     controller: ../controllers/quadruped_rough.yaml}
generation:
  scenarios: ../generation/obstacles.yaml
  # The pairs walk with the controller the operator drives with and the runs are made with
  # (README: the quadruped on drc), so that what a behavior scored is what it does there.
  controller: ../controllers/quadruped_rough.yaml
  grid:
    quick: ../generation/quadruped_standard_quick.yaml  # 32 behaviors x 21 scenes
    full: ../generation/quadruped_walk_grid.yaml        # 6561 behaviors x 21 scenes
