#include "control/walking_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/velocity_helper.h"
#include "core/convex_hull.h"
#include "core/input_error.h"
#include "core/units.h"

namespace ebba::control {

namespace {

double footRadius(const RobotDescription& r, int leg) {
  const auto& cols = r.links[r.legs[leg].foot_link].collisions;
  for (const auto& c : cols) {
    if (c.kind == CollisionKind::Sphere) return c.size.x();
  }
  return cols.empty() ? 0.0 : cols.front().size.x();
}

Eigen::Vector2d rotate(const Eigen::Vector2d& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

// Roll and pitch (rad) of an orientation, ZYX convention.
Eigen::Vector2d rollPitch(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0))};
}

// Static stability margin of `com` over the convex hull of `pts` (x-y; positive inside: the
// distance to the nearest edge; -inf for a degenerate hull, fewer than three feet or a line).
double staticMargin(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& com) {
  std::vector<int> order, hull;
  convexHullXY(pts, 1e-12, order, hull);
  if (hull.size() < 3) return -std::numeric_limits<double>::infinity();
  double margin = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = pts[hull[i]];
    const Eigen::Vector2d e = pts[hull[(i + 1) % hull.size()]] - a;
    margin = std::min(margin, (e.x() * (com.y() - a.y()) - e.y() * (com.x() - a.x())) / e.norm());
  }
  return margin;
}

}  // namespace

WalkingController::WalkingController(const RobotDescription& robot,
                                     const ControllerOptions& options)
    : options_(options),
      schema_(BehaviorSchema::fromRobot(robot)),
      kin_(robot),
      gait_(static_cast<int>(robot.legs.size())),
      interp_(schema_.defaults(), options.blend_time_s) {
  if (!(options_.period_s > 0.0)) throw InputError("control period must be > 0");
  const int n = legCount() == 0 ? static_cast<int>(robot.legs.size()) : legCount();
  ground_z_ = footRadius(robot, 0);
  weight_ = robot.totalMass() * 9.81;
  // The stand pose defines the LocoFrame layout: feet relative to a robot frame at the default
  // body height, centred on the COM horizontally (what eq. 3.4 does for the default behavior).
  const Behavior d = schema_.defaults();
  const std::vector<Eigen::Vector3d> feet = kin_.footPositions(robot.stand_pose);
  const Eigen::Vector3d com = kin_.centerOfMass(robot.stand_pose);
  for (int l = 0; l < n; ++l) {
    Eigen::Vector3d f = feet[l];
    f.x() += d[Param::body_shift_x] - com.x();
    f.y() += d[Param::body_shift_y] - com.y();
    f.z() += d[Param::body_shift_z];
    stand_feet_loco_.push_back(f);
  }
  posture_ = std::make_unique<PostureController>(stand_feet_loco_, d[Param::step_base_x],
                                                 d[Param::step_base_y]);
  for (int l = 0; l < n; ++l) {
    Eigen::Vector3d f = stand_feet_loco_[l];
    f.z() = ground_z_;
    limbs_.emplace_back(f, ground_z_);
  }
  status_.assign(n, LegStatus{});
  offsets_ = gait_.offsets(d[Param::phase_shift]);
  cycle_index_.assign(n, 0);
  swing_start_.assign(n, 0.0);
  for (int l = 0; l < n; ++l) cycle_index_[l] = static_cast<long long>(std::floor(-offsets_[l]));
  q_target_ = robot.stand_pose;
  setEdrEnabled(options_.edr);
}

std::vector<ClampReport> WalkingController::setBehavior(const Behavior& b) {
  std::vector<ClampReport> report;
  interp_.setTarget(schema_.clamp(b, &report));
  return report;
}

void WalkingController::setBehaviorImmediately(const Behavior& b) {
  interp_.reset(schema_.clamp(b));
}

void WalkingController::setEdrEnabled(bool on) {
  options_.edr = on;
  EdrParams p;
  p.enabled = on;
  p.max_stretch = options_.edr_max_stretch;
  p.stretch_speed = options_.edr_stretch_speed;
  for (auto& l : limbs_) l.setEdr(p);
}

void WalkingController::reset() {
  coordinator_ = PeriodCoordinator();
  posture_->resetStability();
  for (int l = 0; l < legCount(); ++l) {
    Eigen::Vector3d f = stand_feet_loco_[l];
    f.z() = ground_z_;
    limbs_[l].resetFoot(f);
    cycle_index_[l] = static_cast<long long>(std::floor(-offsets_[l]));
  }
  global_cycle_ = 0;
  cycle_blended_ = true;
}

SwingParams WalkingController::swingParamsFor(int leg, const Behavior& b) const {
  SwingParams p;
  p.t_lift = b[Param::t_lift];
  p.t_shift = b[Param::t_shift];
  p.t_down = b[Param::t_down];
  // Eq. 3.7/3.8: a swing longer than the gait allows would create flight phases; scale the three
  // swing portions down to the limit.
  const double maxSwing = gait_.maxSwing(b[Param::phase_shift]);
  const double swing = p.swing();
  if (swing > maxSwing && swing > 0.0) {
    const double k = maxSwing / swing;
    p.t_lift *= k;
    p.t_shift *= k;
    p.t_down *= k;
  }
  p.phase_shortage = b[Param::phase_shortage];
  p.step_height = b[Param::step_length_z];
  p.nominal = posture_->nominal(leg, b[Param::step_base_x], b[Param::step_base_y]);
  // The foot lands half a step ahead, turned by half the turn angle (3.3.4): stance then moves
  // it by the full step length and turn angle back to the symmetric rear point.
  const Eigen::Vector2d half(0.5 * b[Param::step_length_x], 0.5 * b[Param::step_length_y]);
  p.landing = rotate(p.nominal, 0.5 * b[Param::turn_rate]) + half;
  return p;
}

const std::vector<double>& WalkingController::update(const ControlInput& in) {
  const double dt = options_.period_s;
  const Behavior& b = interp_.update(dt);
  const int n = legCount();

  // Contact from the foot force sensors.
  const double threshold = options_.contact_share * weight_ / std::max(1, n);
  bool allStance = true;
  for (int l = 0; l < n; ++l) {
    status_[l].contact =
        l < static_cast<int>(in.foot_force.size()) && in.foot_force[l].norm() > threshold;
    allStance = allStance && limbs_[l].inStance();
  }

  // CPG: clock (eq. 3.3 and the stop logic) and gait (phase offsets). The lift guard holds the
  // clock, and the stance motion with it, while a due lift would leave the COM unsupported.
  const bool hold = liftMustWait(in, b, dt);
  lift_held_ = hold;
  const auto wasState = coordinator_.state();
  coordinator_.update(hold ? 0.0 : dt, b[Param::t_cycle], walking_, allStance);
  const double clock = coordinator_.clock();
  if (coordinator_.state() == PeriodCoordinator::State::Stopped &&
      wasState != PeriodCoordinator::State::Stopped) {
    cycle_blended_ = true;  // the interrupted cycle is no evaluation cycle
  }
  const long long g = static_cast<long long>(std::floor(clock));
  if (interp_.blending()) cycle_blended_ = true;
  if (g > global_cycle_ && coordinator_.running()) {
    ++completed_cycles_;
    last_cycle_constant_ = !cycle_blended_ && cycle_revision_ == interp_.revision();
    cycle_revision_ = interp_.revision();
    cycle_blended_ = interp_.blending();
  }
  global_cycle_ = g;

  const std::vector<double> gaitOffsets = gait_.offsets(b[Param::phase_shift]);
  swing_limited_ = b[Param::t_lift] + b[Param::t_shift] + b[Param::t_down] >
                   gait_.maxSwing(b[Param::phase_shift]) + 1e-12;
  for (int l = 0; l < n; ++l) {
    if (limbs_[l].inStance()) offsets_[l] = gaitOffsets[l];
    const long long idx = static_cast<long long>(std::floor(clock - offsets_[l]));
    if (limbs_[l].inStance() && coordinator_.liftAllowed() && idx > cycle_index_[l]) {
      limbs_[l].startSwing(swingParamsFor(l, b));
      swing_start_[l] = static_cast<double>(idx);
    }
    cycle_index_[l] = idx;
  }

  // Stance motion of eq. 3.9: the feet on the ground move by the step length over the part of
  // the cycle that is not the shift; turning rotates them by the turn angle.
  StanceMotion motion;
  if (coordinator_.running() && !hold) {
    const VelocityCommand v = theoreticalVelocity(b);
    motion.v = Eigen::Vector2d(v.vx, v.vy);
    motion.w = v.vrot;
  }
  for (int l = 0; l < n; ++l) {
    const double u = clock - offsets_[l] - swing_start_[l];
    limbs_[l].update(u, dt, motion, status_[l].contact);
  }
  edrCoordinator(in, b);

  // Stability controller: the next lift-off event, and the legs that carry the robot through
  // that whole swing (a leg lifting during it does not count: in a trot the support is the
  // diagonal line, not a triangle).
  std::vector<Eigen::Vector3d> feet(n);
  double nextLift = 1e9, swingsEnd = 0.0;
  std::vector<double> toLift(n, 1e9);
  for (int l = 0; l < n; ++l) {
    feet[l] = limbs_[l].foot();
    const double c = clock - offsets_[l];
    if (limbs_[l].swinging()) {
      swingsEnd = std::max(swingsEnd, limbs_[l].swingParams().swing() - (c - swing_start_[l]));
    } else {
      toLift[l] = std::floor(c) + 1.0 - c;
      nextLift = std::min(nextLift, toLift[l]);
    }
  }
  const double nextSwing = swingParamsFor(0, b).swing();
  std::vector<bool> nextSupport(n, true);
  for (int l = 0; l < n; ++l) {
    nextSupport[l] = !limbs_[l].swinging() && toLift[l] > nextLift + nextSwing;
    if (!limbs_[l].swinging() && toLift[l] <= nextLift + 1e-6) nextSupport[l] = false;
  }
  // The COM may move while no leg is in the air; where the swings overlap without a gap (trot),
  // it moves during them.
  const bool window = swingsEnd <= 0.0 || swingsEnd >= nextLift;
  posture_->updateStability(dt, b[Param::t_cycle], b[Param::com_cpg_scale], coordinator_.running(),
                            !window, coordinator_.liftAllowed() ? nextLift : 1e9, nextSupport,
                            feet);

  // Eq. 3.4/3.5 and the frame transforms of eq. 3.1, then inverse kinematics.
  const Eigen::Vector3d com = kin_.centerOfMass(in.joint_position);
  if (options_.gravity_com_rate > 0.0 && static_cast<int>(in.joint_position.size()) == kin_.dof()) {
    std::vector<Eigen::Vector3d> support;
    for (int l = 0; l < n; ++l) {
      if (limbs_[l].inStance() && status_[l].contact) {
        support.push_back(kin_.footPosition(l, in.joint_position));
      }
    }
    const Eigen::Vector3d gravity = in.orientation.conjugate() * Eigen::Vector3d(0.0, 0.0, -1.0);
    posture_->updateGravity(dt, options_.gravity_com_rate, options_.gravity_com_max, com, support,
                            gravity, loco_robot_.linear());
  }
  loco_robot_ = posture_->robotPose(b, com);
  Eigen::Isometry3d transform = loco_robot_;
  if (options_.attitude_gain > 0.0) {
    const double k = options_.attitude_gain;
    transform.linear() =
        loco_robot_.linear() * (Eigen::AngleAxisd(-k * incl_err_.y(), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-k * incl_err_.x(), Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  }
  const Eigen::Isometry3d robotFromLoco = transform.inverse();
  std::vector<Eigen::Vector3d> targets(n);
  for (int l = 0; l < n; ++l) targets[l] = robotFromLoco * feet[l];
  std::vector<IkResult> results;
  kin_.inverse(targets, q_target_, IkOptions{}, &results);
  for (int l = 0; l < n; ++l) {
    status_[l].phase = limbs_[l].phase();
    status_[l].foot_loco = feet[l];
    status_[l].edr_offset = limbs_[l].edrOffset();
    status_[l].ik_ok = l < static_cast<int>(results.size()) ? results[l].error < 0.005 : true;
  }
  return q_target_;
}

bool WalkingController::liftMustWait(const ControlInput& in, const Behavior& b, double dt) {
  const int n = legCount();
  if (!(options_.lift_guard_s > 0.0) || !coordinator_.liftAllowed() ||
      static_cast<int>(in.joint_position.size()) != kin_.dof()) {
    hold_s_ = 0.0;
    return false;
  }
  // The legs whose lift-off falls into this period (as the gait generator will decide below).
  const double next = coordinator_.clock() + PeriodCoordinator::increment(dt, b[Param::t_cycle]);
  std::vector<bool> due(n, false);
  bool any = false;
  for (int l = 0; l < n; ++l) {
    if (!limbs_[l].inStance()) continue;
    due[l] = static_cast<long long>(std::floor(next - offsets_[l])) > cycle_index_[l];
    any = any || due[l];
  }
  bool wait = false;
  if (any) {
    // The stance legs that stay, and of them the loaded ones, in a gravity-aligned frame.
    const Eigen::Vector2d rp = rollPitch(in.orientation);
    const Eigen::Matrix3d level = (Eigen::AngleAxisd(rp.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(rp.x(), Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
    int staying = 0;
    std::vector<Eigen::Vector2d> loaded;
    for (int m = 0; m < n; ++m) {
      if (!limbs_[m].inStance() || due[m]) continue;
      ++staying;
      if (status_[m].contact) {
        loaded.push_back((level * kin_.footPosition(m, in.joint_position)).head<2>());
      }
    }
    // Only where the gait leaves a polygon standing: a trot's support is a line by design.
    if (staying >= 3) {
      const Eigen::Vector2d com = (level * kin_.centerOfMass(in.joint_position)).head<2>();
      wait = staticMargin(loaded, com) < options_.lift_guard_margin;
    }
  }
  hold_s_ = wait ? hold_s_ + dt : 0.0;
  return wait && hold_s_ <= options_.lift_guard_s + 1e-9;
}

EdrInhibition edrInhibition(int side_x, int side_y, const Eigen::Vector2d& incl_err,
                            double threshold, EdrInhibitionRule rule) {
  EdrInhibition r;
  if (rule == EdrInhibitionRule::Corner) {
    // How much the leg's corner of the body is too high, as an angle: the pitch error raises the
    // front (side_x > 0), the roll error the right (side_y < 0).
    const double c = side_x * incl_err.y() - side_y * incl_err.x();
    r.no_stretch = c > threshold;
    r.no_crouch = c < -threshold;
    return r;
  }
  // Tilted back (pitch error > 0): no stretching in front, no crouching behind; and mirrored.
  if (incl_err.y() > threshold) {
    r.no_stretch |= side_x > 0;
    r.no_crouch |= side_x < 0;
  } else if (incl_err.y() < -threshold) {
    r.no_stretch |= side_x < 0;
    r.no_crouch |= side_x > 0;
  }
  // Left side low (roll error > 0): no stretching on the right, no crouching on the left.
  if (incl_err.x() > threshold) {
    r.no_stretch |= side_y < 0;
    r.no_crouch |= side_y > 0;
  } else if (incl_err.x() < -threshold) {
    r.no_stretch |= side_y > 0;
    r.no_crouch |= side_y < 0;
  }
  return r;
}

const char* edrInhibitionName(EdrInhibitionRule rule) {
  return rule == EdrInhibitionRule::Corner ? "corner" : "axes";
}

bool parseEdrInhibition(const std::string& text, EdrInhibitionRule* out) {
  for (EdrInhibitionRule r : {EdrInhibitionRule::Axes, EdrInhibitionRule::Corner}) {
    if (text == edrInhibitionName(r)) {
      *out = r;
      return true;
    }
  }
  return false;
}

void WalkingController::edrCoordinator(const ControlInput& in, const Behavior& b) {
  const int n = legCount();
  // Eq. 3.10: inclination error = slope + desired body rotation - measured inclination. The
  // slope is the plane through the stance feet, in a gravity-aligned frame.
  const Eigen::Vector2d robot = rollPitch(in.orientation);
  const Eigen::Matrix3d level = (Eigen::AngleAxisd(robot.y(), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(robot.x(), Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  int stance = 0;
  if (static_cast<int>(in.joint_position.size()) == kin_.dof()) {
    for (int l = 0; l < n; ++l) {
      if (!limbs_[l].inStance() || !status_[l].contact) continue;
      const Eigen::Vector3d p = level * kin_.footPosition(l, in.joint_position);
      const Eigen::Vector3d row(p.x(), p.y(), 1.0);
      ata += row * row.transpose();
      atb += row * p.z();
      ++stance;
    }
  }
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();
  if (stance >= 3 && std::fabs(ata.determinant()) > 1e-9) {
    const Eigen::Vector3d abc = ata.ldlt().solve(atb);
    // z = a x + b y: ground rising ahead pitches the robot nose up (negative pitch); rising to
    // the left rolls it left side up (positive roll).
    slope = Eigen::Vector2d(std::atan(abc.y()), -std::atan(abc.x()));
  }
  const Eigen::Vector2d body(b[Param::body_rot_roll], b[Param::body_rot_pitch]);
  incl_err_ = slope + body - robot;
  const double thr = deg2rad(options_.inhibit_deg);
  for (int l = 0; l < n; ++l) {
    const EdrInhibition i = edrInhibition(posture_->sideX(l), posture_->sideY(l), incl_err_, thr,
                                          options_.edr_inhibition);
    limbs_[l].setInhibit(i.no_crouch, i.no_stretch);
  }
  // Body-height compensation: the mean EDR offset of the stance legs is moved out of all legs,
  // so that the body follows the terrain height instead of drifting with the reflexes.
  double mean = 0.0;
  int count = 0;
  for (int l = 0; l < n; ++l) {
    if (limbs_[l].inStance()) {
      mean += limbs_[l].edrOffset();
      ++count;
    }
  }
  if (count > 0 && options_.edr) {
    const double dz = -options_.height_compensation * (mean / count) * options_.period_s;
    for (auto& limb : limbs_) limb.shiftOffset(dz);
  }
}

}  // namespace ebba::control
