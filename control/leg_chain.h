// LegChain: the kinematic chain of one leg of a RobotDescription, from the robot base frame to
// the foot point: forward kinematics, Jacobian and the inverse kinematics that turn Cartesian
// foot targets into joint targets (thesis 3.3.1, "limb kinematics").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/robot_description.h"

namespace ebba::control {

// Most joints a leg may have (the chain's scratch space lives on the stack).
constexpr int kMaxLegDof = 8;
// A leg joint vector without heap allocation (up to kMaxLegDof entries).
using LegVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxLegDof, 1>;

// Numerical settings of LegChain::inverse. Lengths in m, angles in rad. The damping settings are
// relative to the chain's length L (sum of its link offsets), so they suit robots of any size.
struct IkOptions {
  double tolerance = 1e-5;          // m: converged when |target - foot| is below this
  int max_iterations = 100;         // upper bound (warm starts need 1..3, cold ~15)
  double posture_gain = 0.5;        // 0..1: share of the way to the preferred posture (in the
                                    // null space of the task) taken per iteration; 0 = off
  double posture_tolerance = 1e-4;  // rad: the posture is settled when the null-space step is
                                    // below this (iteration continues until it is)
  double max_step = 0.3;            // rad: largest joint change per iteration
  double max_error_step = 0.1;      // x L: the position error is clamped to this per iteration
  double damping = 0.05;            // x L: damping lambda at a singularity (Nakamura-Hanafusa)
  double manipulability_threshold = 0.02;  // sqrt(det(J J^T)) / L^3 below which damping starts
  int restarts = 0;  // if the seed does not lead to the target: retries from this many fixed seeds
                     // spread over the joint ranges (a cold start may need them; a warm start
                     // should not, and a restart may pick another IK branch)
};

struct IkResult {
  Eigen::VectorXd q;       // joint angles (size dof), always within the joint limits
  double error = 0.0;      // m: |target - footPosition(q)|
  bool converged = false;  // error < tolerance
  int iterations = 0;
};

class LegChain {
 public:
  // The chain of robot.legs[leg]. Throws std::out_of_range for a bad index, and
  // std::invalid_argument if the leg has more than kMaxLegDof joints, if its foot link does not
  // hang below its last joint, or if an actuated joint that is not one of the leg's lies between
  // the base and the foot (such a joint would make the leg depend on other legs' angles).
  LegChain(const RobotDescription& robot, int leg);

  int leg() const { return leg_; }
  const std::string& name() const { return name_; }
  int dof() const { return dof_; }
  // Joint indices in RobotDescription::joints and positions in the full (actuated) vector,
  // body to foot.
  const std::vector<int>& jointIndices() const { return joint_index_; }
  const std::vector<int>& actuatedIndices() const { return actuated_index_; }
  // Joint limits (a continuous joint has -inf .. +inf).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  bool withinLimits(const Eigen::Ref<const Eigen::VectorXd>& q, double slack = 0.0) const;
  Eigen::VectorXd clampToLimits(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  // This leg's part of the robot's stand pose.
  const Eigen::VectorXd& standPose() const { return stand_; }
  // The posture the IK prefers among the solutions of the redundant leg (default: stand pose);
  // clamped to the limits.
  const Eigen::VectorXd& preferredPosture() const { return preferred_; }
  void setPreferredPosture(const Eigen::Ref<const Eigen::VectorXd>& q);
  // Sum of the chain's link offsets (m), the scale of the damping settings.
  double length() const { return length_; }
  // Radius of the foot link's first sphere collision (0 if it has none).
  double footRadius() const { return foot_radius_; }

  // The foot point for leg angles q (size dof): the centre of the foot link's first sphere
  // collision (the link's origin if it has none), in the robot base frame. The point that touches
  // the ground is the bottom of that sphere, footRadius() below it along the ground normal.
  Eigen::Vector3d footPosition(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  // Geometric position Jacobian d footPosition / d q (3 x dof), analytic: column i is
  // axis_i x (foot - origin_i) in the base frame.
  Eigen::Matrix3Xd jacobian(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  // Joint angles that put the foot point on target (base frame), from the seed (size dof; a
  // wrong size means the preferred posture). Damped least squares with adaptive damping,
  // clamping loop for the joint limits and the preferred posture in the task's null space; an
  // unreachable target gives the closest point found and converged = false. Never throws.
  IkResult inverse(const Eigen::Vector3d& target, const Eigen::Ref<const Eigen::VectorXd>& seed,
                   const IkOptions& options = {}) const;
  // The same without heap allocation: q holds the seed on entry and the solution on return;
  // result.q is left untouched.
  IkResult solveInPlace(const Eigen::Vector3d& target, LegVector& q,
                        const IkOptions& options = {}) const;

 private:
  using Jacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::ColMajor, 3, kMaxLegDof>;

  // The iteration from the (clamped, finite) seed in q.
  IkResult solveFrom(const Eigen::Vector3d& target, LegVector& q, const IkOptions& options) const;
  // Foot point for q; with J != nullptr also the Jacobian.
  Eigen::Vector3d forward(const double* q, Jacobian* J) const;
  // One clamped, damped step dq; returns the largest component of the posture error projected
  // into the null space (0 at the posture optimum), null_step the size of the posture move.
  double step(const LegVector& q, const Jacobian& J, const Eigen::Vector3d& error, double mu,
              double posture_gain, const IkOptions& options, LegVector& dq,
              double& null_step) const;

  int leg_ = -1;
  std::string name_;
  int dof_ = 0;
  std::vector<int> joint_index_, actuated_index_;
  // Chain: for joint i, the fixed transform from the previous joint's (rotated) frame, or the
  // base, to joint i's frame at q = 0, with all fixed joints in between baked in; then the joint
  // axis (unit, joint frame); finally the foot point in the last joint's frame.
  std::vector<Eigen::Matrix3d> fixed_rotation_;
  std::vector<Eigen::Vector3d> fixed_translation_, axis_;
  Eigen::Vector3d tip_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd lower_, upper_, stand_, preferred_;
  double length_ = 0.0, foot_radius_ = 0.0;
};

}  // namespace ebba::control
