  t_cycle: 3.0
bogus_param: 1
