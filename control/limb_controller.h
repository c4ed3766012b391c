// LimbController: one limb's state pattern generator and EDR reflex (thesis 3.3.4). It turns
// the limb's phase into a Cartesian foot target in the LocoFrame: lift, shift and down phases
// of the swing (eq. 3.6) and the stance, with phase_shortage and turn_rate, and adapts it to the
// terrain by holding on early contact and stretching on missing contact.
#pragma once

#include <Eigen/Core>

#include "control/behavior.h"

namespace ebba::control {

enum class LimbPhase { Stance, Lift, Shift, Down };
const char* limbPhaseName(LimbPhase p);

// What a limb needs of the behavior; latched at the start of each swing so that a swing in
// progress is never distorted by a parameter change (3.3.3: stance-changing parameters are
// applied while the leg is in the air).
struct SwingParams {
  double t_lift = 0.1, t_shift = 0.3, t_down = 0.1;  // portions of the cycle (eq. 3.6)
  double phase_shortage = 0.0;
  double step_height = 0.08;                          // m
  Eigen::Vector2d landing = Eigen::Vector2d::Zero();  // xy where the shift ends (LocoFrame)
  Eigen::Vector2d nominal = Eigen::Vector2d::Zero();  // the limb's stance position
  double swing() const { return t_lift + t_shift + t_down; }
};

struct EdrParams {
  bool enabled = true;
  double stretch_speed = 0.15;  // m/s a missing-contact leg is stretched
  double max_stretch = 0.12;    // m below the nominal ground
  double max_hold = 0.25;       // m above it
};

// The motion of the LocoFrame's stance feet during one period: every foot on the ground moves
// by -v dt and rotates by -w dt about the LocoFrame origin (3.3.4).
struct StanceMotion {
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // m/s
  double w = 0.0;                               // rad/s
};

class LimbController {
 public:
  // `ground_z`: foot-centre height on level ground in the LocoFrame (the foot radius).
  LimbController(const Eigen::Vector3d& initial_foot, double ground_z);

  // Starts a swing with these parameters (the caller decides when: lift allowed, phase wrap).
  void startSwing(const SwingParams& p);
  // Advances the limb to `swing_progress` (portion of the cycle since the swing started; only
  // used while swinging) over dt, with the stance motion and the contact sensor.
  void update(double swing_progress, double dt, const StanceMotion& motion, bool contact);

  // EDR coordinator hooks (3.3.4): inhibit crouching (holding high) or stretching.
  void setInhibit(bool no_crouch, bool no_stretch) {
    no_crouch_ = no_crouch;
    no_stretch_ = no_stretch;
  }
  void setEdr(const EdrParams& p) { edr_ = p; }
  // Body-height compensation: moves the EDR offset by dz (the coordinator keeps the sum).
  void shiftOffset(double dz) { offset_ += dz; }
  // Put the foot back to a position on the ground (reset, stop).
  void resetFoot(const Eigen::Vector3d& foot);

  LimbPhase phase() const { return phase_; }
  bool inStance() const { return phase_ == LimbPhase::Stance; }
  bool swinging() const { return phase_ != LimbPhase::Stance; }
  // Foot-centre target in the LocoFrame.
  Eigen::Vector3d foot() const { return {xy_.x(), xy_.y(), ground_z_ + z_ + offset_}; }
  double edrOffset() const { return offset_; }
  const SwingParams& swingParams() const { return params_; }

 private:
  void moveWithStance(double dt, const StanceMotion& m);

  double ground_z_;
  Eigen::Vector2d xy_;
  double z_ = 0.0;       // swing height above the ground reference (open loop)
  double offset_ = 0.0;  // EDR offset (+ holds higher, - stretches lower)
  LimbPhase phase_ = LimbPhase::Stance;
  SwingParams params_;
  EdrParams edr_;
  bool no_crouch_ = false, no_stretch_ = false;
  // Swing bookkeeping.
  Eigen::Vector2d shift_start_xy_ = Eigen::Vector2d::Zero();
  double lift_start_z_ = 0.0, lift_start_offset_ = 0.0, shift_start_z_ = 0.0;
  double down_start_z_ = 0.0;
  bool shift_started_ = false, down_started_ = false;
  bool holding_ = false;  // contact found in the down phase: keep this height
};

// Cubic ease (zero slope at both ends): the spline interpolator of 3.3.4.
inline double smoothstep(double u) {
  u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
  return u * u * (3.0 - 2.0 * u);
}

}  // namespace ebba::control
