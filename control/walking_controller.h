// WalkingController: the modular CPG of thesis 3.3 assembled. It reads what a robot driver
// provides (joint angles, foot forces, body orientation) and writes joint targets; it knows
// nothing of the simulator. Modules: behavior interpolator, period coordinator and gait
// generator (CPG), posture controller, one limb controller per leg, EDR coordinator, frame
// transforms (eq. 3.1) and inverse kinematics.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "control/behavior.h"
#include "control/behavior_interpolator.h"
#include "control/gait_generator.h"
#include "control/limb_controller.h"
#include "control/period_coordinator.h"
#include "control/posture_controller.h"
#include "control/robot_kinematics.h"
#include "core/robot_description.h"

namespace ebba::control {

struct ControlInput {
  std::vector<double> joint_position;                               // per actuated joint (rad)
  std::vector<Eigen::Vector3d> foot_force;                          // per leg, robot frame (N)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // IMU, robot in world
};

// The EDR coordinator's inhibition (3.3.4, eq. 3.10). Axes is the thesis' rule: a pitch error
// beyond the threshold inhibits stretching of the legs in front (or behind) and crouching of the
// others, a roll error the same for the right and left legs, each axis by itself. Corner (EBBA's)
// combines the two: a leg's stretching is inhibited when its corner of the body is too high by
// more than the threshold (side_x * pitch error - side_y * roll error), its crouching when too
// low. For an error about one axis both rules agree; for a tilt about a diagonal, the legs on the
// diagonal's axis are free under Corner. A four-legged robot standing on two diagonal feet is
// tilted about the other diagonal: under Axes each of the two hanging legs is on the high side
// of one axis and may not stretch to the ground, under Corner they do.
enum class EdrInhibitionRule { Axes, Corner };

struct EdrInhibition {
  bool no_crouch = false, no_stretch = false;
};

// The inhibition of one leg, by its side (side_x: +1 front, -1 rear, 0 middle; side_y: +1 left,
// -1 right) and the inclination error of eq. 3.10 (roll x, pitch y; rad).
EdrInhibition edrInhibition(int side_x, int side_y, const Eigen::Vector2d& incl_err,
                            double threshold, EdrInhibitionRule rule);

// "axes" or "corner", and back (false for any other text).
const char* edrInhibitionName(EdrInhibitionRule rule);
bool parseEdrInhibition(const std::string& text, EdrInhibitionRule* out);

struct ControllerOptions {
  double period_s = 0.01;       // control period
  double blend_time_s = 2.0;    // behavior interpolator
  bool edr = true;              // elevation and depression reflexes
  double contact_share = 0.15;  // contact when |F_z| > share * weight / legs
  double inhibit_deg = 2.0;     // EDR inhibition threshold of the inclination error (eq. 3.10)
  EdrInhibitionRule edr_inhibition = EdrInhibitionRule::Axes;  // the thesis' rule
  double height_compensation = 0.5;  // 1/s: EDR coordinator's body-height compensation rate
  // Share of the measured inclination error (eq. 3.10) that the frame transform of eq. 3.1
  // corrects: 0 is the open-loop posture, 1 expresses the foot targets in the measured body
  // attitude (the legs on the low side extend, which rights the body). Off by default: on an
  // incline correcting towards the stance feet's plane unloads the stance legs (on the DRC
  // ramp a ripple gait stood on three of its five stance feet with the COM outside them), and
  // on flat ground both robots walk as steadily without it (README: the attitude correction).
  double attitude_gain = 0.0;
  // Stability controller's feedback on the gravity-projected COM (3.3.3): rate of the loop
  // (1/s, 0 switches it off) and the largest body shift it may command (m).
  double gravity_com_rate = 1.0;
  double gravity_com_max = 0.1;
  // EDR (3.3.4): how far a leg without support is stretched below the nominal ground (m). The
  // thesis stretches "as long as no kinematic boundaries are violated": beyond the leg's reach
  // the inverse kinematics holds the leg straight, so this only bounds the body drop.
  double edr_max_stretch = 0.2;
  double edr_stretch_speed = 0.15;  // m/s a leg without support is stretched
  // Lift guard (EBBA's addition to 3.3.2 and 3.3.3): a lift that is due waits, with the clock
  // and the stance motion, while the loaded stance feet that would remain do not hold the
  // gravity-projected COM inside their support polygon by `lift_guard_margin` (m; 3.3.3: "the
  // COM projected along the gravity vector g must lay within the support polygon"), at most
  // `lift_guard_s` (0 switches it off). Only where three or more legs would stay standing.
  double lift_guard_s = 0.0;
  double lift_guard_margin = 0.02;
};

// The ranges the command lines (ebba and ebba-station) accept for the options above.
struct OptionRange {
  double lo, hi;
};
inline constexpr OptionRange kLiftGuardRange{0.0, 10.0}, kLiftGuardMarginRange{-0.1, 0.2},
    kAttitudeGainRange{0.0, 1.0}, kGravityComRateRange{0.0, 20.0};

struct LegStatus {
  LimbPhase phase = LimbPhase::Stance;
  bool contact = false;
  Eigen::Vector3d foot_loco = Eigen::Vector3d::Zero();  // foot target, LocoFrame
  double edr_offset = 0.0;
  bool ik_ok = true;
};

class WalkingController {
 public:
  WalkingController(const RobotDescription& robot, const ControllerOptions& options = {});

  const BehaviorSchema& schema() const { return schema_; }
  // The commanded behavior: clamped to the limits (what was out of range is returned) and
  // blended in by the interpolator.
  std::vector<ClampReport> setBehavior(const Behavior& b);
  void setBehaviorImmediately(const Behavior& b);
  // Walking requested (false: the period coordinator's stop logic).
  void setWalking(bool walking) { walking_ = walking; }
  bool walking() const { return walking_; }
  void setEdrEnabled(bool on);

  // One control period: joint targets for the input.
  const std::vector<double>& update(const ControlInput& in);
  // Back to standing with the feet under the stand pose (after a reset of the robot).
  void reset();

  const Behavior& appliedBehavior() const { return interp_.current(); }
  const Behavior& commandedBehavior() const { return interp_.target(); }
  bool blending() const { return interp_.blending(); }
  const PeriodCoordinator& clock() const { return coordinator_; }
  const std::vector<LegStatus>& legs() const { return status_; }
  int legCount() const { return static_cast<int>(limbs_.size()); }
  const RobotKinematics& kinematics() const { return kin_; }
  const GaitGenerator& gait() const { return gait_; }
  // Completed global step cycles, and whether the last one ran with one constant behavior
  // (no blend, no new target): the trigger of an evaluation (thesis 4.3).
  long long completedCycles() const { return completed_cycles_; }
  bool lastCycleConstant() const { return last_cycle_constant_; }
  // Swing portions were scaled down to respect eq. 3.8 in the last period.
  bool swingLimited() const { return swing_limited_; }
  // The lift guard held the clock in the last period.
  bool liftHeld() const { return lift_held_; }
  // Measured inclination error of eq. 3.10 (roll, pitch; rad).
  Eigen::Vector2d inclinationError() const { return incl_err_; }
  // The stability controller's COM offsets (LocoFrame, m): the gait's support-polygon
  // trajectory and the gravity feedback that shifts the body uphill on an incline.
  Eigen::Vector2d comOffset() const { return posture_->comOffset(); }
  Eigen::Vector2d gravityOffset() const { return posture_->gravityOffset(); }
  Eigen::Isometry3d locoToRobot() const { return loco_robot_; }
  const std::vector<double>& jointTargets() const { return q_target_; }

 private:
  SwingParams swingParamsFor(int leg, const Behavior& b) const;
  void edrCoordinator(const ControlInput& in, const Behavior& b);
  bool liftMustWait(const ControlInput& in, const Behavior& b, double dt);

  ControllerOptions options_;
  BehaviorSchema schema_;
  RobotKinematics kin_;
  GaitGenerator gait_;
  BehaviorInterpolator interp_;
  PeriodCoordinator coordinator_;
  std::unique_ptr<PostureController> posture_;
  std::vector<LimbController> limbs_;
  std::vector<LegStatus> status_;
  std::vector<double> offsets_;         // per-leg lift-off phase, updated while the leg stands
  std::vector<long long> cycle_index_;  // floor(clock - offset) at the last period
  std::vector<double> swing_start_;     // clock - offset at the start of the current swing
  std::vector<Eigen::Vector3d> stand_feet_loco_;
  std::vector<double> q_target_;
  double ground_z_ = 0.0;
  double weight_ = 0.0;
  bool walking_ = false;
  bool swing_limited_ = false;
  bool lift_held_ = false;
  double hold_s_ = 0.0;  // how long the lift guard has held the current lift
  long long completed_cycles_ = 0;
  long long global_cycle_ = 0;
  long long cycle_revision_ = -1;
  bool cycle_blended_ = false;
  bool last_cycle_constant_ = false;
  Eigen::Vector2d incl_err_ = Eigen::Vector2d::Zero();
  Eigen::Isometry3d loco_robot_ = Eigen::Isometry3d::Identity();
};

}  // namespace ebba::control
