# Thesis 7.1 (figs 7.1 - 7.4): velocity_x from 0.025 m/s up to 0.15 m/s and back down in
# 0.025 m/s steps, each command held 10 s (11 commands: the ideal end point is 9 m ahead); the
# heading is corrected toward the x axis by eq. 7.1 (c_x = 10 m).
steps:
  - {at_s: 0,   velocity: [0.025, 0, 0]}
  - {at_s: 10,  velocity: [0.05, 0, 0]}
  - {at_s: 20,  velocity: [0.075, 0, 0]}
  - {at_s: 30,  velocity: [0.1, 0, 0]}
  - {at_s: 40,  velocity: [0.125, 0, 0]}
  - {at_s: 50,  velocity: [0.15, 0, 0]}
  - {at_s: 60,  velocity: [0.125, 0, 0]}
  - {at_s: 70,  velocity: [0.1, 0, 0]}
  - {at_s: 80,  velocity: [0.075, 0, 0]}
  - {at_s: 90,  velocity: [0.05, 0, 0]}
  - {at_s: 100, velocity: [0.025, 0, 0]}
correction_m: 10
duration_s: 110
