# The quadruped's standard knowledge base (`ebba kb standard --robot quadruped`): the scripted
# DRC operator (4.4.1) and the automated evaluation (4.4.2) of Table 7.1's parameters over the
# obstacle scenes; the full scale is Table 7.1's grid (3^8 behaviors, the size of CSA_Walk).
description: quadruped operator on drc and a grid over obstacle scenes
recordings:
  # The operator drives with the corner rule and the lift guard (ebba walk --help): with the
  # thesis' controller the quadruped tips over on the ridge of inclined bricks. Without the
  # attitude correction and with a faster COM feedback (README: the quadruped on drc): with the
  # defaults its front legs overreach where the ramp's plateau ends and it tips over there.
  - {operator: drc_quadruped, track: drc, schedule: ../schedules/drc_quadruped.yaml, seed: 1,
     controller: {edr_inhibition: corner, lift_guard_s: 1.0, attitude_gain: 0.0,
                  gravity_com_rate: 2.0}}
generation:
  scenarios: ../generation/obstacles.yaml
  # The pairs walk with the controller the operator drives with and the runs are made with
  # (README: the quadruped on drc), so that what a behavior scored is what it does there.
  controller: {edr_inhibition: corner, lift_guard_s: 1.0, attitude_gain: 0.0,
               gravity_com_rate: 2.0}
  grid:
    quick: ../generation/quadruped_standard_quick.yaml  # 32 behaviors x 21 scenes
    full: ../generation/quadruped_walk_grid.yaml        # 6561 behaviors x 21 scenes
