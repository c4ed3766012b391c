# Thesis 7.1: velocity_x in 0.025 m/s steps up and down again, each held 10 s; the heading is
# corrected toward the x axis by eq. 7.1 (c_x = 10 m).
steps:
  - {at_s: 0,  velocity: [0.025, 0, 0]}
  - {at_s: 10, velocity: [0.05, 0, 0]}
  - {at_s: 20, velocity: [0.075, 0, 0]}
  - {at_s: 30, velocity: [0.05, 0, 0]}
  - {at_s: 40, velocity: [0.025, 0, 0]}
correction_m: 10
duration_s: 50
