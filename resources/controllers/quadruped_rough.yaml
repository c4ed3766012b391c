# The quadruped's controller on rough ground (`--controller resources/controllers/quadruped_rough.yaml`;
# README: Controller files, and the quadruped on drc). Its standard knowledge base is recorded and
# generated with it (resources/standard/quadruped.yaml), so a run that uses that knowledge walks
# with it too. On flat ground the thesis' controller (no file) walks the trot faster: the lift
# guard holds a trot's lifts.
#
# The EDR inhibits a leg by how high its corner of the body is, not each axis by itself: a
# quadruped on two diagonal feet is tilted about the other diagonal, and under the thesis' rule
# both hanging legs may neither stretch nor crouch.
edr_inhibition: corner
# A due lift waits up to 1 s while the staying feet do not hold the gravity-projected COM (3.3.3):
# with the thesis' controller the quadruped tips over on the ridge of inclined bricks.
lift_guard_s: 1.0
# No attitude correction in the frame transform of eq. 3.1 (the default since it was found to
# unload the stance legs on inclines; kept here so that the file stands on its own): correcting a
# quarter of the inclination error asks the front legs for more than their reach where the
# ramp's plateau ends, and the robot tips over there.
attitude_gain: 0.0
# The COM feedback on the gravity projection twice as fast as the default (1/s): with the
# attitude correction off it is what keeps the body over the feet on the inclines.
gravity_com_rate: 2.0
