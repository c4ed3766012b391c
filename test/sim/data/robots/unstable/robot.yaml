name: unstable
description: "Test robot whose physics diverges (for the divergence checks)."
urdf: robot.urdf
base_link: body
legs:
  - name: unstable
    joints: [shoulder]
    foot_link: foot
stand_pose:
  shoulder: 1.5
stand_height: 0.05
servo:
  position_gain: 100000.0
