# The fixed parameters of quadruped_walk_grid.yaml: the shipped defaults with a forward step,
# so that every generated behavior walks (the grid varies the rest, Table 7.1).
step_length_x: 0.1
