#include "adaptation/leg_odometry.h"

#include <cmath>

namespace ebba::adaptation {

namespace {

double yawOf(const Eigen::Matrix3d& r) {
  return std::atan2(r(1, 0), r(0, 0));
}

}  // namespace

LegOdometry::LegOdometry(const Eigen::Isometry3d& start) {
  reset(start);
}

void LegOdometry::reset(const Eigen::Isometry3d& start) {
  pose_ = start;
  yaw_ = yawOf(start.linear());
  distance_ = 0.0;
  unsupported_ = 0;
  have_previous_ = false;
  previous_feet_.clear();
  previous_contact_.clear();
}

void LegOdometry::update(const EvaluationSample& s) {
  // Orientation: the IMU's roll and pitch under the integrated heading. The gyro's rate about
  // gravity is its robot-frame rate rotated by the current tilt.
  const Eigen::Matrix3d imu = s.orientation.normalized().toRotationMatrix();
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(-yawOf(imu), Eigen::Vector3d::UnitZ()) * imu;
  if (have_previous_ && std::isfinite(s.dt) && s.dt > 0.0 && s.gyro.allFinite()) {
    yaw_ += (tilt * s.gyro).z() * s.dt;
  }
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()) * tilt;

  // Position: a foot in contact now and in the previous period stood still in the world, so
  // p + R f is constant for it; the base moved by R_prev f_prev - R f (averaged over such feet).
  if (have_previous_) {
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    int feet = 0;
    const size_t n = std::min(
        {s.foot_pos.size(), s.contact.size(), previous_feet_.size(), previous_contact_.size()});
    for (size_t l = 0; l < n; ++l) {
      if (!s.contact[l] || !previous_contact_[l] || !s.foot_pos[l].allFinite()) continue;
      shift += previous_rotation_ * previous_feet_[l] - rotation * s.foot_pos[l];
      ++feet;
    }
    if (feet > 0) {
      shift /= feet;
      pose_.translation() += shift;
      distance_ += shift.head<2>().norm();
    } else {
      ++unsupported_;
    }
  }
  pose_.linear() = rotation;
  previous_rotation_ = rotation;
  previous_feet_ = s.foot_pos;
  previous_contact_ = s.contact;
  have_previous_ = true;
}

}  // namespace ebba::adaptation
