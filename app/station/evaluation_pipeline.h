// EvaluationPipeline: the self-evaluation side of the Station (thesis 3.4, 3.5, 4.3). Every
// control period it feeds the robot's sensor readings to the performance evaluator and samples
// the terrain beneath and ahead of the robot for the state context; when the CPG completes a
// step cycle that ran with one constant behavior it yields an experience (b, z, p).
#pragma once

#include <optional>

#include "adaptation/evaluation_sample.h"
#include "adaptation/experience.h"
#include "adaptation/features.h"
#include "adaptation/performance_evaluator.h"
#include "adaptation/state_context.h"
#include "control/walking_controller.h"
#include "sim/robot.h"
#include "sim/terrain.h"

namespace ebba::app {

struct EvaluationOptions {
  double context_period_s = 0.1;  // terrain sampling period (s)
  double patch_m = 0.08;          // elevation grid patch (thesis 3.5)
  double roi_margin_m = 0.1;      // around the nominal footprint
  double smoothing_s = 1.0;       // sliding window of the configurator's context (thesis 5.3)
  double min_diff_m = 0.02;       // Algorithm 1
};

class EvaluationPipeline {
 public:
  EvaluationPipeline(const RobotDescription& robot, const EvaluationOptions& options = {});

  // One control period after the controller ran. `base` (ground truth) only places the
  // elevation map: on the real robot this is the map's localization (thesis 3.2: SLAM).
  void update(double time_s, double dt, const sim::SensorReadings& sensors,
              const control::WalkingController& controller, const sim::Terrain& terrain,
              const sim::BaseState& base);

  // The experience of the step cycle that just completed, if it was a valid evaluation cycle
  // (taken once).
  std::optional<adaptation::Experience> takeExperience();

  const adaptation::PerformanceValues& livePerformance() const { return live_p_; }
  const adaptation::ContextValues& liveContext() const { return live_z_; }
  // Power (W) and force-angle margin (deg) of the latest sample, for scoring.
  double instantPower() const { return instant_power_; }
  // The terms of that power (eq. 3.14), for telemetry and the calibration figures.
  const adaptation::PowerTerms& instantPowerTerms() const { return instant_terms_; }
  double instantDsa() const { return live_p_.dsa; }
  // The smoothed context of the region the robot walks into during the next cycle: the
  // configurator's input.
  adaptation::ContextValues contextAhead() const { return ahead_.value(); }
  // The direction of motion (rad, heading frame: 0 forward, pi/2 left) of a commanded velocity,
  // along which Algorithm 1 takes its neighbours; 0 when the robot does not translate.
  static double motionDirection(double vx, double vy);
  long long cyclesEvaluated() const { return cycles_; }
  long long cyclesDiscarded() const { return discarded_; }
  void reset();

 private:
  ElevationGrid sampleMap(const sim::Terrain& terrain, const Eigen::Vector2d& centre, double yaw,
                          double length, double width) const;

  EvaluationOptions options_;
  adaptation::PerformanceEvaluator evaluator_;
  adaptation::EvaluationSample sample_;
  adaptation::CycleFilter cycle_context_;
  adaptation::ContextSmoother ahead_;
  adaptation::ContextOptions context_options_;
  adaptation::PerformanceValues live_p_;
  adaptation::ContextValues live_z_;
  std::optional<adaptation::Experience> pending_;
  double instant_power_ = 0.0;
  adaptation::PowerTerms instant_terms_;
  double next_context_time_ = 0.0;
  double cycle_start_time_ = 0.0;
  long long last_cycle_count_ = 0;
  long long cycles_ = 0, discarded_ = 0;
};

}  // namespace ebba::app
