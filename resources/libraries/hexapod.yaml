# Behavior library of the SpaceClimber-like hexapod (thesis 4.2; limits: Table 5.1).
# Units as stored in knowledge bases: degrees for slopes, velocity_rot (deg/s) and dsa;
# roughness in % of the maximum step height; SI otherwise (see adaptation/features.h).
# User manual: resources/libraries/README.md
robot: hexapod
id_prefix: S               # Table 4.1: S = SpaceClimber
description: "SpaceClimber-like hexapod walking with the modular CPG"
setups:                    # experiences of different setups never mix (thesis 4.2)
  sim: {code: S, description: "ODE simulation (ebba sim, ebba-station)"}
  real: {code: R, description: "the physical robot"}
motion_controllers:
  cpg: {description: "modular central pattern generator (thesis 3.3)"}
actions:
  walk:
    description: "follow motion commands with a commanded posture (thesis 3.4)"
    motion_controllers: [cpg]
    commanded: [velocity_x, velocity_y, velocity_rot, body_height, body_width]
    maximize: [ssm, dsa]                 # meta targets: target value = best limit
    minimize: [power, epd, vibration]
behavior:
  adaptable: all           # SSM_Full varies all 19 parameters (Table 4.1)
  limits: {}               # name: [min, max] or [min, max, default]; within the robot's limits
  defaults: {}             # name: value; the robot's defaults otherwise
context_limits:            # Table 5.1
  slope_x: [-35, 35]             # deg
  slope_y: [-35, 35]             # deg
  obstacle_height: [-0.1, 0.4]   # m
  roughness: [0, 100]            # %
performance_limits:        # Table 5.1
  velocity_x: [-0.1, 0.4]        # m/s
  velocity_y: [-0.1, 0.1]        # m/s
  velocity_rot: [-10, 10]        # deg/s
  body_height: [0.15, 0.5]       # m
  body_width: [0.5, 1.3]         # m
  ssm: [0.0, 0.5]                # m
  dsa: [0, 65]                   # deg
  power: [50, 450]               # W
  epd: [0, 4]                    # Wh/m
  vibration: [0, 10]             # (rad/s)^2
