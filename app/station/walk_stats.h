// WalkStats: what a walk achieved, from ground truth: distance, mean velocity in the heading
// frame against the theoretical velocity of eq. 3.9, heading drift, path deviation, body
// attitude, falls, and what it cost (the evaluation's power feature, eq. 3.14: energy, mean power,
// energy per metre walked). Shared by `ebba walk` and the tests.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <vector>

#include "app/station/station.h"

namespace ebba::app {

// Where the body's velocity came from, over the steady part (heading frame, m/s; thesis 3.3.4:
// eq. 3.9 assumes the body moves exactly with the stance feet). Per control period the feet
// that carry load in this period and the last give, each, the identity
//   body displacement = - R d(foot in robot frame) - dR (foot in robot frame) + d(foot in world),
// averaged over those feet (the four terms add up to the mean velocity): the joints' stance stroke,
// the body's rotation about them, and the slip of the foot centres on the ground (sliding and
// rolling). `targets` is the stroke the joint targets asked for in the same periods: joints -
// targets is what the servos' tracking added on the ground.
struct StanceVelocity {
  Eigen::Vector2d joints = Eigen::Vector2d::Zero();
  Eigen::Vector2d targets = Eigen::Vector2d::Zero();
  Eigen::Vector2d rotation = Eigen::Vector2d::Zero();
  Eigen::Vector2d slip = Eigen::Vector2d::Zero();
  // The body's own motion in the periods without such a foot (a flight or a fall about an edge).
  Eigen::Vector2d unsupported = Eigen::Vector2d::Zero();
  double supported_share = 0.0;  // of the steady periods, those with a loaded foot
  double loaded_share = 0.0;     // of the stance legs' periods, those with the foot loaded
};

class WalkStats {
 public:
  WalkStats(const Station& station, bool follow_path);
  // Once per control period.
  void sample(const Station& station);
  nlohmann::json report(const Station& station) const;

  // Straight-line displacement from the start (m), and the length of the way the base took.
  double distance() const { return (last_xy_ - start_xy_).norm(); }
  double pathLength() const { return distance_; }
  // Mean velocity over the steady part (after the first cycle and the blend): x, y in the
  // heading frame (m/s), rotation (rad/s).
  Eigen::Vector3d meanVelocity() const;
  double headingDriftDeg(const Station& station) const;
  double meanPathDeviation() const { return dev_n_ ? dev_sum_ / dev_n_ : 0.0; }
  double rmsRollPitchDeg() const;
  // Energy of the evaluation's power feature over the whole walk (Wh), its mean power (W), and
  // the energy per metre of displacement from the start (Wh/m; NaN below 0.1 m).
  double energyWh() const { return energy_j_ / 3600.0; }
  double meanPowerW() const;
  double whPerM() const;
  // Mean of the power (W) and epd (Wh/m) features of the step cycles evaluated during the walk
  // (NaN: none).
  double cyclePowerW() const;
  double cycleEpdWhPerM() const;
  StanceVelocity stanceVelocity() const;
  // Share of the steady part's physics steps each actuated joint spent at its speed and at its
  // torque limit.
  std::vector<double> speedLimitedShare(const Station& station) const;
  std::vector<double> torqueLimitedShare(const Station& station) const;

 private:
  bool follow_;
  double settle_time_;
  Eigen::Vector2d start_xy_ = Eigen::Vector2d::Zero(), last_xy_ = Eigen::Vector2d::Zero();
  double distance_ = 0.0;
  bool steady_ = false;
  double t_steady_ = 0.0, yaw_steady_ = 0.0, yaw_unwrapped_ = 0.0, last_yaw_ = 0.0;
  Eigen::Vector2d v_sum_ = Eigen::Vector2d::Zero();
  double v_time_ = 0.0, t_last_ = 0.0;
  double dev_sum_ = 0.0;
  long dev_n_ = 0;
  double rp2_sum_ = 0.0;
  long rp_n_ = 0;
  double energy_j_ = 0.0, energy_time_ = 0.0;
  adaptation::PowerTerms terms_j_;  // energy per term of the power model (J)
  long long seen_experiences_ = 0;
  double cycle_power_sum_ = 0.0, cycle_epd_sum_ = 0.0;
  long cycle_power_n_ = 0, cycle_epd_n_ = 0;
  // Stance velocity: the last period's feet (robot and world frame), targets, loads, rotation.
  struct FootSample {
    Eigen::Vector3d robot, world, target;
    bool loaded = false;
  };
  std::vector<FootSample> feet_;
  Eigen::Matrix3d last_rotation_ = Eigen::Matrix3d::Identity();
  bool have_feet_ = false;
  Eigen::Vector2d sv_joints_ = Eigen::Vector2d::Zero(), sv_targets_ = Eigen::Vector2d::Zero(),
                  sv_rotation_ = Eigen::Vector2d::Zero(), sv_slip_ = Eigen::Vector2d::Zero(),
                  sv_unsupported_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d last_base_ = Eigen::Vector3d::Zero();
  long sv_periods_ = 0, sv_supported_ = 0, sv_stance_ = 0, sv_loaded_ = 0;
  sim::DriveLimitCounts limits_at_steady_;
  void sampleStance(const Station& station, bool steady);
};

}  // namespace ebba::app
