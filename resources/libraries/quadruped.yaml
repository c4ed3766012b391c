# Behavior library of the Charlie-like quadruped (thesis 4.2, chapter 7).
# The thesis gives no normalization table for Charlie; these limits follow Table 5.1's layout and
# the 28 kg quadruped's mobility: slower (velocity_x up to 0.2 m/s), lower power (40-400 W, the
# electronics baseline is 40 W), a narrower support polygon (ssm up to 0.25 m) and a body height
# of 0.30-0.50 m around the default body_shift_z of 0.42 m. Units: see hexapod.yaml.
# User manual: resources/libraries/README.md
robot: quadruped
id_prefix: C               # Table 4.1: C = Charlie
description: "Charlie-like quadruped walking and trotting with the modular CPG"
setups:
  sim: {code: S, description: "ODE simulation (ebba sim, ebba-station)"}
  real: {code: R, description: "the physical robot"}
motion_controllers:
  cpg: {description: "modular central pattern generator (thesis 3.3)"}
actions:
  walk:
    description: "follow motion commands with a commanded posture (thesis 3.4, chapter 7)"
    motion_controllers: [cpg]
    commanded: [velocity_x, velocity_y, velocity_rot, body_height, body_width]
    maximize: [ssm, dsa]
    minimize: [power, epd, vibration]
behavior:
  # Table 7.1: the eight parameters varied for CSA_Full (on flat ground), and two an operator
  # on obstacles needs (the DRC track's presets, resources/behaviors/quadruped_*.yaml): the
  # stance width against tipping sideways and the body's pitch over the ridge of inclined
  # bricks. Without them the configurator applies their defaults whatever it draws on.
  adaptable: [step_length_z, turn_rate, t_cycle, phase_shift, step_base_x, body_shift_x,
              body_shift_z, com_cpg_scale, step_base_y, body_rot_pitch]
  limits: {}
  defaults: {}
context_limits:
  slope_x: [-25, 25]             # deg
  slope_y: [-25, 25]             # deg
  obstacle_height: [-0.1, 0.3]   # m
  roughness: [0, 100]            # %
performance_limits:
  velocity_x: [-0.05, 0.2]       # m/s
  velocity_y: [-0.05, 0.05]      # m/s
  velocity_rot: [-8, 8]          # deg/s
  body_height: [0.3, 0.5]        # m
  body_width: [0.2, 0.6]         # m
  ssm: [0.0, 0.25]               # m
  dsa: [0, 65]                   # deg
  power: [40, 400]               # W (40 W: the electronics alone)
  epd: [0, 6]                    # Wh/m
  vibration: [0, 10]             # (rad/s)^2
