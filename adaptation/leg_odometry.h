// LegOdometry: the robot's own estimate of its pose from contact odometry and the IMU, the pose
// the sensed terrain map is built with when ground truth is not used (thesis 3.5 builds its map
// from "point cloud data and pose information"; on the real robots that pose came from their own
// localization, never from a simulator). Roll and pitch are the IMU's (gravity-referenced, they
// do not drift); heading is the integral of the gyro's rate about gravity (it drifts with the
// gyro's noise); the position moves with the feet that stay in contact from one period to the
// next, each assumed fixed on the ground (it drifts with slip and kinematic error).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "adaptation/evaluation_sample.h"

namespace ebba::adaptation {

class LegOdometry {
 public:
  // Starts at a known pose (the track's start, as the thesis' runs start from a known place).
  explicit LegOdometry(const Eigen::Isometry3d& start = Eigen::Isometry3d::Identity());
  void reset(const Eigen::Isometry3d& start);

  // One control period: s.orientation (roll and pitch), s.gyro and s.dt (heading), s.foot_pos
  // and s.contact (position). Feet are matched by index with the previous period's.
  void update(const EvaluationSample& s);

  // The estimated base pose (robot frame -> world).
  const Eigen::Isometry3d& pose() const { return pose_; }
  double yaw() const { return yaw_; }
  // Length of the estimated path so far (m), to state drift per metre walked.
  double distance() const { return distance_; }
  // Periods in which no foot stayed in contact (the position then stood still).
  long long periodsWithoutSupport() const { return unsupported_; }

 private:
  Eigen::Isometry3d pose_;
  double yaw_ = 0.0;
  double distance_ = 0.0;
  long long unsupported_ = 0;
  bool have_previous_ = false;
  Eigen::Matrix3d previous_rotation_ = Eigen::Matrix3d::Identity();
  std::vector<Eigen::Vector3d> previous_feet_;
  std::vector<bool> previous_contact_;
};

}  // namespace ebba::adaptation
