#include "adaptation/leg_odometry.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/rotation.h"

namespace ebba::adaptation {

void LegOdometryOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string("odometry: ") + name + " must be > 0, not " +
                                  std::to_string(v));
    }
  };
  positive(feet_agreement_m_s, "feet_agreement_m_s");
  positive(velocity_time_constant_s, "velocity_time_constant_s");
  positive(slip_window_s, "slip_window_s");
  positive(slip_velocity_decay_s, "slip_velocity_decay_s");
  positive(slip_enter_m_s, "slip_enter_m_s");
  positive(slip_leave_m_s, "slip_leave_m_s");
  if (slip_leave_m_s > slip_enter_m_s) {
    throw std::invalid_argument("odometry: slip_leave_m_s must be <= slip_enter_m_s");
  }
  if (!gravity.allFinite()) throw std::invalid_argument("odometry: gravity must be finite");
}

LegOdometry::LegOdometry(const Eigen::Isometry3d& start, const LegOdometryOptions& options,
                         const Eigen::Vector3d& velocity)
    : options_(options) {
  options_.validate();
  reset(start, velocity);
}

void LegOdometry::reset(const Eigen::Isometry3d& start, const Eigen::Vector3d& velocity) {
  pose_ = start;
  yaw_ = yawOf(start.linear());
  distance_ = 0.0;
  unsupported_ = 0;
  feet_rejected_ = 0;
  slip_periods_ = 0;
  have_previous_ = false;
  previous_feet_.clear();
  previous_contact_.clear();
  previous_delta_velocity_ = Eigen::Vector3d::Constant(NAN);
  previous_delta_angle_ = Eigen::Vector3d::Constant(NAN);
  velocity_ = velocity.allFinite() ? velocity : Eigen::Vector3d::Zero();
  corrections_.clear();
  unexplained_.setZero();
  disagreement_.setZero();
  slipping_ = false;
}

void LegOdometry::update(const EvaluationSample& s) {
  // Orientation: the IMU's roll and pitch under the integrated heading. The gyro's rate about
  // gravity is its robot-frame rate rotated by the current tilt.
  const Eigen::Matrix3d imu = s.orientation.normalized().toRotationMatrix();
  const Eigen::Matrix3d tilt = tiltOf(imu);
  const bool timed = std::isfinite(s.dt) && s.dt > 0.0;
  // The period's mean body rate: from the IMU's delta angle where it has one (the rate at the
  // sample alone aliases the body's vibration: degrees of heading over minutes of striding in
  // place), else the gyro's rate at the sample.
  const bool have_angle = s.delta_angle.allFinite() && previous_delta_angle_.allFinite();
  const Eigen::Vector3d rate = have_angle && timed
                                   ? Eigen::Vector3d((s.delta_angle - previous_delta_angle_) / s.dt)
                                   : s.gyro;
  if (have_previous_ && timed && rate.allFinite()) {
    // The rate of the Z-Y-X yaw from the body rates: (w_y sin(roll) + w_z cos(roll)) /
    // cos(pitch).
    const double roll = rollOf(tilt);
    const double cp = std::cos(pitchOf(tilt));
    if (cp > 1e-3) yaw_ += (rate.y() * std::sin(roll) + rate.z() * std::cos(roll)) / cp * s.dt;
  }
  const Eigen::Matrix3d rotation = rotZ(yaw_) * tilt;

  if (have_previous_) {
    // The IMU's prediction of the velocity: the previous estimate plus the velocity change it
    // measured (its delta velocity is the specific force integrated, so gravity is added back).
    const bool imu_ok = options_.reject_slip && timed && s.delta_velocity.allFinite() &&
                        previous_delta_velocity_.allFinite();
    Eigen::Vector3d predicted = velocity_;
    if (imu_ok) {
      predicted += (s.delta_velocity - previous_delta_velocity_) + options_.gravity * s.dt;
    }

    // A foot in contact now and in the previous period stood still in the world, so p + R f is
    // constant for it: the base moved by R_prev f_prev - R f.
    shifts_.clear();
    const size_t n = std::min(
        {s.foot_pos.size(), s.contact.size(), previous_feet_.size(), previous_contact_.size()});
    for (size_t l = 0; l < n; ++l) {
      if (!s.contact[l] || !previous_contact_[l] || !s.foot_pos[l].allFinite()) continue;
      shifts_.push_back(previous_rotation_ * previous_feet_[l] - rotation * s.foot_pos[l]);
    }
    // A foot far from the stance feet's median slips alone (with three or more to compare).
    if (options_.reject_slip && timed && shifts_.size() >= 3) {
      Eigen::Vector3d median;
      for (int k = 0; k < 3; ++k) {
        axis_.clear();
        for (const Eigen::Vector3d& d : shifts_) axis_.push_back(d[k]);
        std::nth_element(axis_.begin(), axis_.begin() + axis_.size() / 2, axis_.end());
        median[k] = axis_[axis_.size() / 2];
      }
      const double limit = options_.feet_agreement_m_s * s.dt;
      const size_t before = shifts_.size();
      shifts_.erase(std::remove_if(shifts_.begin(), shifts_.end(),
                                   [&](const Eigen::Vector3d& d) {
                                     return (d - median).head<2>().norm() > limit;
                                   }),
                    shifts_.end());
      feet_rejected_ += static_cast<long long>(before - shifts_.size());
    }

    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    if (!shifts_.empty()) {
      for (const Eigen::Vector3d& d : shifts_) shift += d;
      shift /= static_cast<double>(shifts_.size());
      if (imu_ok) {
        const Eigen::Vector3d legs = shift / s.dt;
        const double w = std::min(1.0, s.dt / options_.slip_window_s);
        const double k = std::min(1.0, s.dt / options_.velocity_time_constant_s);
        if (!slipping_) {
          // Believed: the estimate moves toward the feet; the part of that the IMU did not
          // feel is summed over the window.
          const Eigen::Vector3d correction = k * (legs - predicted);
          velocity_ = predicted + correction;
          corrections_.emplace_back(s.time_s, correction.head<2>());
          unexplained_ += correction.head<2>();
          while (!corrections_.empty() &&
                 corrections_.front().first <= s.time_s - options_.slip_window_s) {
            unexplained_ -= corrections_.front().second;
            corrections_.pop_front();
          }
          if (unexplained_.norm() > options_.slip_enter_m_s) {
            // Every stance foot slides: stop believing them.
            slipping_ = true;
            disagreement_ = (legs - velocity_).head<2>();
            corrections_.clear();
            unexplained_.setZero();
          }
        } else {
          // A sliding foot still stands on the ground: the feet keep the height.
          velocity_ = predicted;
          velocity_.z() += k * (legs.z() - predicted.z());
          // Feet that all slide while the IMU feels no acceleration: most likely the robot
          // strides in place. Nothing measures its velocity now, and an error in it would be
          // integrated for as long as the slide lasts, so it decays (the IMU still adds every
          // acceleration it feels).
          velocity_.head<2>() *= 1.0 - std::min(1.0, s.dt / options_.slip_velocity_decay_s);
          disagreement_ += w * ((legs - predicted).head<2>() - disagreement_);
          if (disagreement_.norm() < options_.slip_leave_m_s) slipping_ = false;
        }
        if (slipping_) {
          // The IMU carries the horizontal position; the feet keep the height.
          ++slip_periods_;
          shift.head<2>() = velocity_.head<2>() * s.dt;
        }
      }
    } else {
      ++unsupported_;
      if (imu_ok) {
        velocity_ = predicted;
        shift = predicted * s.dt;
      }
    }
    pose_.translation() += shift;
    distance_ += shift.head<2>().norm();
  }
  pose_.linear() = rotation;
  previous_rotation_ = rotation;
  previous_feet_ = s.foot_pos;
  previous_contact_ = s.contact;
  previous_delta_velocity_ = s.delta_velocity;
  previous_delta_angle_ = s.delta_angle;
  have_previous_ = true;
}

}  // namespace ebba::adaptation
