# A small standard recipe for the test of `ebba kb standard`: two short recordings and a
# 2-behavior grid over 2 scenes.
description: test recipe
recordings:
  - {operator: short_a, track: flat, schedule: short_schedule.yaml, seed: 1}
  - {operator: short_b, track: flat, schedule: short_schedule.yaml, seed: 2}
generation:
  scenarios: scenes.yaml
  grid:
    quick: grid.yaml
    full: grid.yaml
configurator:
  context_exponent: 7.5
