duration_s: 1e12
