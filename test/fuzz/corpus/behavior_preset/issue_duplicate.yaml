t_cycle: 3.0
t_cycle: 2.0
