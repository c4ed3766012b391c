#include "app/station/walk_stats.h"
#include "core/units.h"

#include <cmath>
#include <limits>

namespace ebba::app {

WalkStats::WalkStats(const Station& station, bool follow_path) : follow_(follow_path) {
  const auto& b = station.controller().commandedBehavior();
  settle_time_ =
      station.time() + station.options().control.blend_time_s + b[control::Param::t_cycle];
  const sim::BaseState s = station.status().base;
  start_xy_ = last_xy_ = s.position.head<2>();
  last_yaw_ = s.rpy().z();
  seen_experiences_ = station.experiencesEvaluated();
}

void WalkStats::sample(const Station& station) {
  const sim::BaseState s = station.status().base;
  const Eigen::Vector3d rpy = s.rpy();
  const double t = station.time();
  const Eigen::Vector2d xy = s.position.head<2>();
  distance_ += (xy - last_xy_).norm();
  last_xy_ = xy;
  double dyaw = rpy.z() - last_yaw_;
  dyaw = std::atan2(std::sin(dyaw), std::cos(dyaw));
  yaw_unwrapped_ += dyaw;
  last_yaw_ = rpy.z();
  if (!steady_ && t >= settle_time_) {
    limits_at_steady_ = station.simulation().robot().driveLimits();
    steady_ = true;
    t_steady_ = t;
    yaw_steady_ = yaw_unwrapped_;
    t_last_ = t;
  }
  if (steady_) {
    const double dt = t - t_last_;
    t_last_ = t;
    const double c = std::cos(rpy.z()), sn = std::sin(rpy.z());
    const Eigen::Vector2d v = s.linear_velocity.head<2>();
    v_sum_ += dt * Eigen::Vector2d(c * v.x() + sn * v.y(), -sn * v.x() + c * v.y());
    v_time_ += dt;
    rp2_sum_ += rpy.x() * rpy.x() + rpy.y() * rpy.y();
    ++rp_n_;
  }
  sampleStance(station, steady_);
  if (follow_) {
    dev_sum_ += station.follower().project(xy).distance;
    ++dev_n_;
  }
  const double dt = station.options().control.period_s;
  const double power = station.evaluation().instantPower();
  if (std::isfinite(power)) {
    energy_j_ += power * dt;
    energy_time_ += dt;
    adaptation::PowerTerms t = station.evaluation().instantPowerTerms();
    t *= dt;
    terms_j_ += t;
  }
  if (station.experiencesEvaluated() != seen_experiences_ && station.lastExperience()) {
    seen_experiences_ = station.experiencesEvaluated();
    const auto& p = station.lastExperience()->p;
    if (std::isfinite(p[7])) {
      cycle_power_sum_ += p[7];
      ++cycle_power_n_;
    }
    if (std::isfinite(p[8])) {
      cycle_epd_sum_ += p[8];
      ++cycle_epd_n_;
    }
  }
}

namespace {
// No walking robot covers this in one control period (10 m/s at the 10 ms period).
constexpr double kSetBackM = 0.1;
}  // namespace

void WalkStats::sampleStance(const Station& station, bool steady) {
  const sim::Robot& robot = station.simulation().robot();
  const control::RobotKinematics& kin = station.controller().kinematics();
  const int legs = kin.legCount();
  const sim::BaseState base = robot.groundTruth();
  const Eigen::Matrix3d rot = base.orientation.toRotationMatrix();
  const std::vector<Eigen::Vector3d> feet = kin.footPositions(robot.trueJointPositions());
  const std::vector<Eigen::Vector3d> targets = kin.footPositions(robot.jointTargets());
  // Loaded: the controller's contact rule (ControllerOptions::contact_share) on the true force.
  const double load =
      station.options().control.contact_share * robot.totalMass() * 9.81 / std::max(1, legs);
  std::vector<double> fz(legs, 0.0);
  for (const sim::ContactRecord& c : station.simulation().world().contacts()) {
    if (c.robot == robot.index() && c.foot >= 0 && c.foot < legs)
      fz[c.foot] += c.forceOnRobot().z();
  }
  std::vector<FootSample> now(legs);
  for (int l = 0; l < legs; ++l) {
    now[l] = {feet[l], base.position + rot * feet[l], targets[l], fz[l] > load};
  }
  // A robot set back after a fall moved without walking: that period counts for nothing.
  const bool setBack = have_feet_ && (base.position - last_base_).norm() > kSetBackM;
  if (steady && have_feet_ && !setBack && static_cast<int>(feet_.size()) == legs) {
    // Heading frame of this period (yaw of the base).
    const double yaw = base.rpy().z();
    const Eigen::Matrix2d heading =
        Eigen::Rotation2Dd(-yaw).toRotationMatrix();  // world -> heading
    Eigen::Vector3d joints = Eigen::Vector3d::Zero(), tgt = Eigen::Vector3d::Zero(),
                    turn = Eigen::Vector3d::Zero(), slip = Eigen::Vector3d::Zero();
    int k = 0;
    for (int l = 0; l < legs; ++l) {
      const FootSample& a = feet_[l];
      const FootSample& b = now[l];
      if (station.controller().legs()[l].phase == control::LimbPhase::Stance) {
        ++sv_stance_;
        sv_loaded_ += b.loaded;
      }
      if (!a.loaded || !b.loaded) continue;
      joints -= rot * (b.robot - a.robot);
      tgt -= rot * (b.target - a.target);
      turn -= (rot - last_rotation_) * a.robot;
      slip += b.world - a.world;
      ++k;
    }
    ++sv_periods_;
    if (k > 0) {
      ++sv_supported_;
      sv_joints_ += heading * joints.head<2>() / k;
      sv_targets_ += heading * tgt.head<2>() / k;
      sv_rotation_ += heading * turn.head<2>() / k;
      sv_slip_ += heading * slip.head<2>() / k;
    } else {
      sv_unsupported_ += heading * (base.position - last_base_).head<2>();
    }
  }
  feet_ = std::move(now);
  last_rotation_ = rot;
  last_base_ = base.position;
  have_feet_ = true;
}

StanceVelocity WalkStats::stanceVelocity() const {
  StanceVelocity v;
  if (sv_periods_ == 0 || v_time_ <= 0.0) return v;
  // Displacements summed over the steady periods, divided by the steady time.
  v.joints = sv_joints_ / v_time_;
  v.targets = sv_targets_ / v_time_;
  v.rotation = sv_rotation_ / v_time_;
  v.slip = sv_slip_ / v_time_;
  v.unsupported = sv_unsupported_ / v_time_;
  v.supported_share = static_cast<double>(sv_supported_) / sv_periods_;
  v.loaded_share = sv_stance_ ? static_cast<double>(sv_loaded_) / sv_stance_ : 0.0;
  return v;
}

namespace {
std::vector<double> shares(const std::vector<long long>& now, const std::vector<long long>& then,
                           long long steps) {
  std::vector<double> out(now.size(), 0.0);
  if (steps <= 0) return out;
  for (size_t i = 0; i < now.size(); ++i) {
    const long long before = i < then.size() ? then[i] : 0;
    out[i] = static_cast<double>(now[i] - before) / static_cast<double>(steps);
  }
  return out;
}
}  // namespace

std::vector<double> WalkStats::speedLimitedShare(const Station& station) const {
  const sim::DriveLimitCounts& c = station.simulation().robot().driveLimits();
  return shares(c.speed, limits_at_steady_.speed, steady_ ? c.steps - limits_at_steady_.steps : 0);
}

std::vector<double> WalkStats::torqueLimitedShare(const Station& station) const {
  const sim::DriveLimitCounts& c = station.simulation().robot().driveLimits();
  return shares(c.torque, limits_at_steady_.torque,
                steady_ ? c.steps - limits_at_steady_.steps : 0);
}

double WalkStats::meanPowerW() const {
  return energy_time_ > 0.0 ? energy_j_ / energy_time_ : std::numeric_limits<double>::quiet_NaN();
}

double WalkStats::whPerM() const {
  // Per metre of displacement (a robot swaying on the spot covers a way but no distance).
  return distance() >= 0.1 ? energyWh() / distance() : std::numeric_limits<double>::quiet_NaN();
}

double WalkStats::cyclePowerW() const {
  return cycle_power_n_ ? cycle_power_sum_ / cycle_power_n_
                        : std::numeric_limits<double>::quiet_NaN();
}

double WalkStats::cycleEpdWhPerM() const {
  return cycle_epd_n_ ? cycle_epd_sum_ / cycle_epd_n_ : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector3d WalkStats::meanVelocity() const {
  if (v_time_ <= 0.0) return Eigen::Vector3d::Zero();
  return {v_sum_.x() / v_time_, v_sum_.y() / v_time_,
          (yaw_unwrapped_ - yaw_steady_) / std::max(1e-9, t_last_ - t_steady_)};
}

double WalkStats::headingDriftDeg(const Station& station) const {
  // Heading change beyond what the commanded turn explains, over the steady part.
  const control::VelocityCommand theo =
      control::theoreticalVelocity(station.controller().appliedBehavior());
  const double span = t_last_ - t_steady_;
  return rad2deg(yaw_unwrapped_ - yaw_steady_ - theo.vrot * span);
}

double WalkStats::rmsRollPitchDeg() const {
  return rp_n_ ? rad2deg(std::sqrt(rp2_sum_ / rp_n_)) : 0.0;
}

nlohmann::json WalkStats::report(const Station& station) const {
  const Eigen::Vector3d v = meanVelocity();
  const control::VelocityCommand theo =
      control::theoreticalVelocity(station.controller().appliedBehavior());
  const sim::BaseState s = station.status().base;
  nlohmann::json j = {
      {"sim_time_s", station.time()},
      {"distance_m", distance()},
      {"path_length_m", distance_},
      {"velocity_actual_mps", {v.x(), v.y(), rad2deg(v.z())}},
      {"velocity_theoretical_mps", {theo.vx, theo.vy, rad2deg(theo.vrot)}},
      {"heading_drift_deg",
       follow_ ? nlohmann::json(nullptr) : nlohmann::json(headingDriftDeg(station))},
      {"falls", station.status().falls},
      {"rms_roll_pitch_deg", rmsRollPitchDeg()},
      {"base_end", poseJson(s)},
      {"completed_cycles", station.controller().completedCycles()},
  };
  auto numberOrNull = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  j["energy"] = {{"energy_wh", energyWh()},
                 {"mean_power_w", numberOrNull(meanPowerW())},
                 {"wh_per_m", numberOrNull(whPerM())},
                 {"cycle_power_w", numberOrNull(cyclePowerW())},
                 {"cycle_epd_wh_per_m", numberOrNull(cycleEpdWhPerM())}};
  if (energy_time_ > 0.0) {
    // Mean power of each term of the model (W).
    const double T = energy_time_;
    j["energy"]["terms_w"] = {{"electronics", terms_j_.electronics_w / T},
                              {"drive_electronics", terms_j_.drive_electronics_w / T},
                              {"mechanical", terms_j_.mechanical_w / T},
                              {"copper", terms_j_.copper_w / T},
                              {"friction", terms_j_.friction_w / T}};
  }
  const StanceVelocity sv = stanceVelocity();
  auto xy = [](const Eigen::Vector2d& v) { return nlohmann::json::array({v.x(), v.y()}); };
  j["stance_velocity_mps"] = {{"joints", xy(sv.joints)},
                              {"targets", xy(sv.targets)},
                              {"rotation", xy(sv.rotation)},
                              {"slip", xy(sv.slip)},
                              {"unsupported", xy(sv.unsupported)},
                              {"sum", xy(sv.joints + sv.rotation + sv.slip + sv.unsupported)},
                              {"supported_share", sv.supported_share},
                              {"loaded_share", sv.loaded_share}};
  // Per joint, the share of the steady part at the drive's speed and torque limits (joints that
  // never reached one are left out).
  const auto& desc = station.simulation().robotDescription();
  const std::vector<double> speed = speedLimitedShare(station);
  const std::vector<double> torque = torqueLimitedShare(station);
  nlohmann::json limits = {{"speed", nlohmann::json::object()},
                           {"torque", nlohmann::json::object()}};
  for (size_t i = 0; i < desc.actuated.size() && i < speed.size(); ++i) {
    const std::string& name = desc.joints[desc.actuated[i]].name;
    if (speed[i] > 0.0) limits["speed"][name] = speed[i];
    if (torque[i] > 0.0) limits["torque"][name] = torque[i];
  }
  j["drive_limit_share"] = limits;
  if (follow_) {
    j["path_deviation_mean_m"] = meanPathDeviation();
    j["path_done"] = station.status().path_done;
  }
  return j;
}

}  // namespace ebba::app
