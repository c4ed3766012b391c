// PostureController (thesis 3.3.3): the posture compositor (basic stance from step_base_x/y
// plus per-limb offsets; body shift and rotation, eq. 3.4 with the COM of eq. 3.5) and the
// stability controller (a smooth COM trajectory toward the centre of the coming support
// polygon, scaled by com_cpg_scale, a quarter cycle ahead of the limbs; and the feedback that
// keeps the COM projected along gravity over the target, which shifts the body uphill).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "control/behavior.h"

namespace ebba::control {

class PostureController {
 public:
  // stand_feet: foot points of the stand pose in the LocoFrame; the per-limb offsets o_l are
  // what the stand pose adds to the basic stance of the default step_base_x/y.
  PostureController(const std::vector<Eigen::Vector3d>& stand_feet, double default_base_x,
                    double default_base_y);

  // Posture compositor: the stance position of leg l for a basic stance s_base.
  Eigen::Vector2d nominal(int leg, double step_base_x, double step_base_y) const;
  // -1 rear, 0 middle, +1 front; -1 right, +1 left: the leg's place in the basic stance.
  int sideX(int leg) const { return sx_[leg]; }
  int sideY(int leg) const { return sy_[leg]; }

  // Stability controller (3.3.3): when the next lift-off is at most a quarter cycle away
  // (`cycles_to_lift`) and `hold` is false, the COM offset moves on a spline to the centre of the
  // support polygon of that coming swing (`next_support`), relative to the centre of all feet and
  // scaled by com_cpg_scale, arriving at lift-off; with `hold` (a leg in the air that lands
  // before the next lift-off) it waits. Not moving: back to the centre of the stance.
  void updateStability(double dt, double t_cycle, double scale, bool moving, bool hold,
                       double cycles_to_lift, const std::vector<bool>& next_support,
                       const std::vector<Eigen::Vector3d>& feet);
  Eigen::Vector2d comOffset() const { return com_offset_; }
  void resetStability() {
    com_offset_.setZero();
    gravity_offset_.setZero();
    transition_ = false;
  }

  // Stability controller, feedback on the gravity-projected COM (3.3.3: "controlling the error
  // between actual COM projection and the target point automatically introduces a body shift
  // when walking in inclines"). `com`, `feet_in_contact` and `gravity` are measured in the
  // robot frame (kinematic COM of eq. 3.5, the feet of the stance legs with contact, the unit
  // gravity direction from the IMU); `robot_in_loco` turns robot-frame vectors into the
  // LocoFrame. The COM target is where the COM projects along the support plane's normal; the
  // error is the gravity projection's distance from it, which on an incline points downhill by
  // the COM height times the tangent of the slope. A first-order loop at `rate` (1/s) moves the
  // body against it, by at most `max_shift` (m). Fewer than three feet: no plane, it holds.
  // Tilts below 3 deg count as level ground (walking noise); the error is phased in up to 6 deg.
  void updateGravity(double dt, double rate, double max_shift, const Eigen::Vector3d& com,
                     const std::vector<Eigen::Vector3d>& feet_in_contact,
                     const Eigen::Vector3d& gravity, const Eigen::Matrix3d& robot_in_loco);
  Eigen::Vector2d gravityOffset() const { return gravity_offset_; }
  // The latest measured error: gravity projection minus normal projection (LocoFrame, m).
  Eigen::Vector2d gravityError() const { return gravity_error_; }

  // Eq. 3.4: LocoFrame -> RobotFrame for the behavior, the COM offset and the measured COM in
  // the robot frame (eq. 3.5). Horizontally the COM is placed at the body shift plus the
  // stability offset and the gravity offset; vertically body_shift_z is the height of the robot
  // frame itself, so that the default behavior reproduces the stand pose.
  Eigen::Isometry3d robotPose(const Behavior& b, const Eigen::Vector3d& com_in_robot) const;

 private:
  std::vector<Eigen::Vector2d> offsets_;
  std::vector<int> sx_, sy_;
  Eigen::Vector2d com_offset_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d gravity_offset_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d gravity_error_ = Eigen::Vector2d::Zero();
  // The spline of the current transition.
  bool transition_ = false;
  Eigen::Vector2d from_ = Eigen::Vector2d::Zero(), to_ = Eigen::Vector2d::Zero();
  double span_ = 0.0;  // cycles from the transition start to the lift-off
};

}  // namespace ebba::control
