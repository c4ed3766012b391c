  drive: velocity
velocity: [0.1, 0, 0]
