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
};

}  // namespace ebba::app
