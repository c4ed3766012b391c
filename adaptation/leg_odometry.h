// LegOdometry: the robot's own estimate of its pose from contact odometry and the IMU, the pose
// the sensed terrain map is built with when ground truth is not used (thesis 3.5 builds its map
// from "point cloud data and pose information"; on the real robots that pose came from their own
// localization, never from a simulator). Roll and pitch are the IMU's (gravity-referenced, they
// do not drift); heading is the integral of the gyro's rate about gravity (it drifts with the
// gyro's noise); the position moves with the feet that stay in contact from one period to the
// next, each assumed fixed on the ground (it drifts with slip and kinematic error).
//
// Slip: a foot that slides moves the estimate by its slide. Two checks catch it (the idea of
// legged state estimators that fuse leg kinematics with the IMU, e.g. Bloesch et al. 2013, here
// as a complementary filter with a gate): a foot whose kinematic velocity disagrees with the
// other stance feet's median slips alone and is left out; and the stance feet's consensus is
// compared with the velocity the IMU predicts (its delta velocity added to the previous
// estimate). One period's kinematic velocity is noisy (about 0.1 m/s per foot over 10 ms on the
// shipped robots), so the estimate follows the feet slowly, and what it had to change that the
// IMU did not see (the feet's unexplained acceleration, summed over a sliding window) tells slip
// from motion: a true change of speed is felt by the IMU, a slide of every foot at once, as
// when the robot strides in place against an obstacle, is not. Beyond slip_enter_m_s the feet
// are not believed and the IMU carries the position, its velocity decaying (nothing measures
// it then: the robot most likely stands), until the feet's low-passed velocity agrees with it
// again (within slip_leave_m_s). Without the IMU's delta velocity only the first check runs.
#pragma once

#include <Eigen/Geometry>
#include <deque>
#include <utility>
#include <vector>

#include "adaptation/evaluation_sample.h"

namespace ebba::adaptation {

struct LegOdometryOptions {
  bool reject_slip = true;
  // m/s: a stance foot further than this from the median kinematic velocity of the stance feet
  // over one period slips alone (three times one foot's noise).
  double feet_agreement_m_s = 0.3;
  // s: the velocity estimate follows the feet's consensus with this time constant (between
  // corrections it moves with the IMU's delta velocity).
  double velocity_time_constant_s = 0.5;
  // s: the window over which the feet's unexplained velocity change is summed, and the time
  // constant of their low-passed disagreement with the IMU while they slide.
  double slip_window_s = 1.0;
  // m/s (horizontal): an unexplained change beyond slip_enter_m_s is slip; while sliding, the
  // feet are believed again when they agree with the IMU within slip_leave_m_s.
  double slip_enter_m_s = 0.05;
  double slip_leave_m_s = 0.025;
  // s: while every foot slides, the horizontal velocity estimate decays with this time
  // constant (the robot most likely strides in place; nothing else measures it then).
  double slip_velocity_decay_s = 2.0;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // m/s^2, the world's
  void validate() const;  // std::invalid_argument naming the first bad field
};

class LegOdometry {
 public:
  // Starts at a known pose (the track's start, as the thesis' runs start from a known place),
  // standing still (the robot is placed standing, at the start and after a failure) unless a
  // velocity (world frame) is given.
  explicit LegOdometry(const Eigen::Isometry3d& start = Eigen::Isometry3d::Identity(),
                       const LegOdometryOptions& options = {},
                       const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
  void reset(const Eigen::Isometry3d& start,
             const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());

  // One control period: s.orientation (roll and pitch), s.gyro and s.dt (heading), s.foot_pos
  // and s.contact (position), s.delta_velocity (slip). Feet are matched by index with the
  // previous period's.
  void update(const EvaluationSample& s);

  // The estimated base pose (robot frame -> world).
  const Eigen::Isometry3d& pose() const { return pose_; }
  double yaw() const { return yaw_; }
  // The estimated base velocity (world frame; zero without the IMU's delta velocity).
  const Eigen::Vector3d& velocity() const { return velocity_; }
  // Length of the estimated path so far (m), to state drift per metre walked.
  double distance() const { return distance_; }
  // Periods in which no foot stayed in contact (the position then stood still, or moved with
  // the IMU's prediction).
  long long periodsWithoutSupport() const { return unsupported_; }
  // Feet left out because they disagreed with the others, and periods in which the stance
  // feet's consensus was taken for slip (the IMU carried the position).
  long long feetRejected() const { return feet_rejected_; }
  long long slipPeriods() const { return slip_periods_; }
  bool slipping() const { return slipping_; }
  const LegOdometryOptions& options() const { return options_; }

 private:
  LegOdometryOptions options_;
  Eigen::Isometry3d pose_;
  double yaw_ = 0.0;
  double distance_ = 0.0;
  long long unsupported_ = 0, feet_rejected_ = 0, slip_periods_ = 0;
  bool have_previous_ = false;
  Eigen::Matrix3d previous_rotation_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> previous_feet_;
  std::vector<bool> previous_contact_;
  Eigen::Vector3d previous_delta_velocity_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d previous_delta_angle_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  // Believing the feet: the corrections of the last slip_window_s (time, m/s) and their sum.
  std::deque<std::pair<double, Eigen::Vector2d>> corrections_;
  Eigen::Vector2d unexplained_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d disagreement_ = Eigen::Vector2d::Zero();  // sliding: low-passed, m/s
  bool slipping_ = false;
  // Scratch (kept for its capacity).
  std::vector<Eigen::Vector3d> shifts_;
  std::vector<double> axis_;
};

}  // namespace ebba::adaptation
