# control: locomotion (kinematics, CPG, posture, limbs, reflexes). Knows nothing of sim/.
