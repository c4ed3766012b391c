// Rotations: the heading (yaw about the world's vertical axis) of a rotation and the tilt that
// remains without it. One definition for the evaluator, the odometry, the simulator's attitude
// and the state context's heading frame.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ebba {

// The yaw of a rotation (robot -> world), in (-pi, pi]: the angle of its x axis projected onto
// the horizontal plane (Z-Y-X Euler angles' first), rad.
inline double yawOf(const Eigen::Matrix3d& r) {
  return std::atan2(r(1, 0), r(0, 0));
}
inline double yawOf(const Eigen::Isometry3d& t) {
  return yawOf(Eigen::Matrix3d(t.linear()));
}

// The roll and pitch of a rotation (Z-Y-X Euler angles' third and second), rad; they do not
// depend on its yaw.
inline double rollOf(const Eigen::Matrix3d& r) {
  return std::atan2(r(2, 1), r(2, 2));
}
inline double pitchOf(const Eigen::Matrix3d& r) {
  return std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
}

// The rotation about the world's vertical axis by `yaw` rad.
inline Eigen::Matrix3d rotZ(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// The tilt of a rotation: the same rotation with its yaw removed (robot -> heading frame).
inline Eigen::Matrix3d tiltOf(const Eigen::Matrix3d& r) {
  return rotZ(-yawOf(r)) * r;
}

}  // namespace ebba
