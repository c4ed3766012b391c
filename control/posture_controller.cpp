#include "control/posture_controller.h"

#include <algorithm>
#include <cmath>

#include "control/limb_controller.h"

namespace ebba::control {

PostureController::PostureController(const std::vector<Eigen::Vector3d>& stand_feet,
                                     double default_base_x, double default_base_y) {
  for (const auto& f : stand_feet) {
    const int sx = f.x() > 0.01 ? 1 : (f.x() < -0.01 ? -1 : 0);
    const int sy = f.y() >= 0.0 ? 1 : -1;
    sx_.push_back(sx);
    sy_.push_back(sy);
    offsets_.push_back(f.head<2>() -
                       Eigen::Vector2d(0.5 * sx * default_base_x, 0.5 * sy * default_base_y));
  }
}

Eigen::Vector2d PostureController::nominal(int leg, double step_base_x, double step_base_y) const {
  return Eigen::Vector2d(0.5 * sx_[leg] * step_base_x, 0.5 * sy_[leg] * step_base_y) +
         offsets_[leg];
}

void PostureController::updateStability(double dt, double t_cycle, double scale, bool moving,
                                        bool hold, double cycles_to_lift,
                                        const std::vector<bool>& next_support,
                                        const std::vector<Eigen::Vector3d>& feet) {
  if (!moving) {
    // Standing: glide back to the centre of the stance within a quarter cycle.
    transition_ = false;
    const double k = std::min(1.0, dt / std::max(0.05, 0.25 * t_cycle));
    com_offset_ -= k * com_offset_;
    return;
  }
  if (hold || cycles_to_lift > 0.25) {
    transition_ = false;  // hold while a leg is in the air or the next lift is far
    return;
  }
  if (!transition_) {
    Eigen::Vector2d all = Eigen::Vector2d::Zero(), sup = Eigen::Vector2d::Zero();
    int nSup = 0;
    for (size_t l = 0; l < feet.size(); ++l) {
      all += feet[l].head<2>();
      if (next_support[l]) {
        sup += feet[l].head<2>();
        ++nSup;
      }
    }
    if (nSup == 0 || feet.empty()) return;
    transition_ = true;
    from_ = com_offset_;
    to_ = scale * (sup / nSup - all / static_cast<double>(feet.size()));
    span_ = std::max(cycles_to_lift, 1e-3);
  }
  const double u = 1.0 - std::max(0.0, cycles_to_lift) / span_;
  com_offset_ = from_ + (to_ - from_) * smoothstep(u);
}

void PostureController::updateGravity(double dt, double rate, double max_shift,
                                      const Eigen::Vector3d& com,
                                      const std::vector<Eigen::Vector3d>& feet_in_contact,
                                      const Eigen::Vector3d& gravity,
                                      const Eigen::Matrix3d& robot_in_loco) {
  if (feet_in_contact.size() < 3 || !(rate > 0.0)) return;
  // Support plane z = a x + b y + c through the contact feet (least squares, robot frame: the
  // body is roughly parallel to it, so the fit is well conditioned).
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const auto& f : feet_in_contact) {
    const Eigen::Vector3d row(f.x(), f.y(), 1.0);
    ata += row * row.transpose();
    atb += row * f.z();
  }
  if (std::fabs(ata.determinant()) < 1e-9) return;
  const Eigen::Vector3d abc = ata.ldlt().solve(atb);
  const Eigen::Vector3d n = Eigen::Vector3d(-abc.x(), -abc.y(), 1.0).normalized();
  const double h = n.dot(com - Eigen::Vector3d(0.0, 0.0, abc.z()));  // COM height over the plane
  const double ng = n.dot(gravity);
  if (!(h > 0.0) || !(ng < -0.2)) return;  // beneath the plane or tilted beyond 78 deg: hold
  const Eigen::Vector3d alongNormal = com - h * n;
  const Eigen::Vector3d alongGravity = com - (h / ng) * gravity;
  const Eigen::Vector3d e = robot_in_loco * (alongGravity - alongNormal);
  // Level ground measures a tilt of a degree or two while walking (the body rocks, feet sink in
  // and slip): below kDeadband no correction, full correction from twice that on, so that the
  // gait on flat ground stays the gait without this loop.
  // (3 pi) / 180 as always, not deg2rad(3.0), which differs in the last bit: the walking
  // tests' trajectories (the 35 deg descent's among them) are pinned to these bits.
  constexpr double kDeadband = 3.0 * M_PI / 180.0;
  const double tilt = std::acos(std::clamp(-ng, -1.0, 1.0));
  const double share = std::clamp((tilt - kDeadband) / kDeadband, 0.0, 1.0);
  gravity_error_ = share * e.head<2>();
  // The error does not depend on the correction (both projections move with the body), so the
  // loop is a low-pass filter of -e: no overshoot, and contact noise is smoothed out.
  const double k = std::min(1.0, rate * dt);
  gravity_offset_ += k * (-gravity_error_ - gravity_offset_);
  const double norm = gravity_offset_.norm();
  if (norm > max_shift && norm > 0.0) gravity_offset_ *= max_shift / norm;
}

Eigen::Isometry3d PostureController::robotPose(const Behavior& b,
                                               const Eigen::Vector3d& com_in_robot) const {
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(b[Param::body_rot_yaw], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(b[Param::body_rot_pitch], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(b[Param::body_rot_roll], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d comTarget(b[Param::body_shift_x] + com_offset_.x() + gravity_offset_.x(),
                                  b[Param::body_shift_y] + com_offset_.y() + gravity_offset_.y(),
                                  0.0);
  // T_loco_robot = T_loco_com * T_robot_com^-1 (eq. 3.4).
  Eigen::Vector3d p = comTarget - r * com_in_robot;
  p.z() = b[Param::body_shift_z];
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = p;
  return t;
}

}  // namespace ebba::control
