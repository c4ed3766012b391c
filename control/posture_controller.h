// PostureController (thesis 3.3.3): the posture compositor (basic stance from step_base_x/y
// plus per-limb offsets; body shift and rotation, eq. 3.4 with the COM of eq. 3.5) and the
// stability controller (a smooth COM trajectory toward the centre of the coming support
// polygon, scaled by com_cpg_scale, a quarter cycle ahead of the limbs).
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
    transition_ = false;
  }

  // Eq. 3.4: LocoFrame -> RobotFrame for the behavior, the COM offset and the measured COM in
  // the robot frame (eq. 3.5). Horizontally the COM is placed at the body shift plus the
  // stability offset; vertically body_shift_z is the height of the robot frame itself, so that
  // the default behavior reproduces the stand pose.
  Eigen::Isometry3d robotPose(const Behavior& b, const Eigen::Vector3d& com_in_robot) const;

 private:
  std::vector<Eigen::Vector2d> offsets_;
  std::vector<int> sx_, sy_;
  Eigen::Vector2d com_offset_ = Eigen::Vector2d::Zero();
  // The spline of the current transition.
  bool transition_ = false;
  Eigen::Vector2d from_ = Eigen::Vector2d::Zero(), to_ = Eigen::Vector2d::Zero();
  double span_ = 0.0;  // cycles from the transition start to the lift-off
};

}  // namespace ebba::control
