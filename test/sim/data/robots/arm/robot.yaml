name: arm
description: "Test robot: one driven arm on a heavy base."
urdf: robot.urdf
base_link: body
legs:
  - name: arm
    joints: [shoulder]
    foot_link: foot
stand_pose:
  shoulder: 0.0
stand_height: 0.05
servo:
  position_gain: 40.0
