#include "control/limb_controller.h"

#include <algorithm>
#include <cmath>

namespace ebba::control {

const char* limbPhaseName(LimbPhase p) {
  switch (p) {
    case LimbPhase::Stance:
      return "stance";
    case LimbPhase::Lift:
      return "lift";
    case LimbPhase::Shift:
      return "shift";
    case LimbPhase::Down:
      return "down";
  }
  return "?";
}

LimbController::LimbController(const Eigen::Vector3d& initial_foot, double ground_z)
    : ground_z_(ground_z), xy_(initial_foot.head<2>()) {
  offset_ = initial_foot.z() - ground_z;
}

void LimbController::resetFoot(const Eigen::Vector3d& foot) {
  xy_ = foot.head<2>();
  z_ = 0.0;
  offset_ = foot.z() - ground_z_;
  phase_ = LimbPhase::Stance;
  holding_ = false;
}

void LimbController::startSwing(const SwingParams& p) {
  params_ = p;
  phase_ = LimbPhase::Lift;
  lift_start_z_ = z_;
  lift_start_offset_ = offset_;
  shift_started_ = down_started_ = false;
  holding_ = false;
}

void LimbController::moveWithStance(double dt, const StanceMotion& m) {
  // Rotate about the LocoFrame origin by -w dt, then translate by -v dt.
  const double a = -m.w * dt;
  const double c = std::cos(a), s = std::sin(a);
  xy_ = Eigen::Vector2d(c * xy_.x() - s * xy_.y(), s * xy_.x() + c * xy_.y()) - m.v * dt;
}

void LimbController::update(double u, double dt, const StanceMotion& motion, bool contact) {
  if (phase_ == LimbPhase::Stance) {
    moveWithStance(dt, motion);
    // EDR in stance: stretch while there is no support, keep the height where there is.
    if (edr_.enabled && !contact && !no_stretch_) {
      offset_ = std::max(offset_ - edr_.stretch_speed * dt, -edr_.max_stretch);
    }
    return;
  }
  // Phase shortage (3.3.4): lift and down are shortened by f_ps, their heights too, and the
  // shift is prolonged; a spline over the shift keeps the full step height at its middle.
  const SwingParams& p = params_;
  const double fps = std::clamp(p.phase_shortage, 0.0, 0.95);
  const double lift = p.t_lift * (1.0 - fps), down = p.t_down * (1.0 - fps);
  const double shift = p.swing() - lift - down;
  const double h = p.step_height, hEdge = p.step_height * (1.0 - fps);

  if (u < lift) {
    phase_ = LimbPhase::Lift;
    moveWithStance(dt, motion);  // keep moving with the ground: a vertical lift (3.3.4)
    const double s = smoothstep(u / lift);
    z_ = lift_start_z_ + (hEdge - lift_start_z_) * s;
  } else if (u < lift + shift) {
    if (!shift_started_) {
      shift_started_ = true;
      shift_start_xy_ = xy_;
      shift_start_z_ = z_;
    }
    phase_ = LimbPhase::Shift;
    const double su = (u - lift) / shift;
    xy_ = shift_start_xy_ + (p.landing - shift_start_xy_) * smoothstep(su);
    // Height: at the edge height, with a spline up to the full step height at mid-shift.
    const double bump = fps > 0.0 ? (h - hEdge) * std::sin(M_PI * su) : 0.0;
    z_ = hEdge + bump + (shift_start_z_ - hEdge) * (1.0 - smoothstep(4.0 * su));
  } else {
    if (!down_started_) {
      down_started_ = true;
      down_start_z_ = z_;
    }
    phase_ = LimbPhase::Down;
    moveWithStance(dt, motion);
    const double du = std::min(1.0, (u - lift - shift) / down);
    const double zOpen = down_start_z_ * (1.0 - smoothstep(du));
    if (edr_.enabled && contact && !holding_ && !no_crouch_) {
      // Early contact: hold the foot where it touched (inverted offset, 3.3.4).
      holding_ = true;
    }
    if (holding_) {
      offset_ = std::min(offset_ + (z_ - zOpen), edr_.max_hold);
    }
    z_ = zOpen;
    if (du >= 1.0) {
      phase_ = LimbPhase::Stance;
      z_ = 0.0;
    }
  }
  // The EDR offset written in the last stance fades out over lift and shift (3.3.4).
  if (phase_ == LimbPhase::Lift || phase_ == LimbPhase::Shift) {
    const double fade = std::clamp(u / (lift + shift), 0.0, 1.0);
    offset_ = lift_start_offset_ * (1.0 - fade);
  }
}

}  // namespace ebba::control
