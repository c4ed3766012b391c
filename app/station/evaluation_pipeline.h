// EvaluationPipeline: the self-evaluation side of the Station (thesis 3.4, 3.5, 4.3). Every
// control period it feeds the robot's sensor readings to the performance evaluator and samples
// the terrain beneath and ahead of the robot for the state context; when the CPG completes a
// step cycle that ran with one constant behavior it yields an experience (b, z, p).
#pragma once

#include <optional>
#include <string>

#include "adaptation/evaluation_sample.h"
#include "adaptation/experience.h"
#include "adaptation/features.h"
#include "adaptation/leg_odometry.h"
#include "adaptation/performance_evaluator.h"
#include "adaptation/state_context.h"
#include "adaptation/surface_map.h"
#include "control/walking_controller.h"
#include "sim/range_sensor.h"
#include "sim/robot.h"
#include "sim/terrain.h"

namespace ebba::app {

// Where the state context comes from (thesis 3.5). GroundTruth samples the simulator's terrain
// exactly at the true pose; Sensed reads it from the multi-level surface map that the robot's
// range sensors and its stance feet build (DESIGN: Perception).
enum class Perception { GroundTruth, Sensed };
// The pose sensed points are placed with: the simulator's, or the robot's own contact odometry
// with the IMU (it drifts).
enum class PerceptionPose { Truth, Odometry };
const char* perceptionName(Perception p);          // "ground-truth", "sensed"
const char* perceptionPoseName(PerceptionPose p);  // "truth", "odometry"
// Parses those names; false for any other text.
bool parsePerception(const std::string& text, Perception* out);
bool parsePerceptionPose(const std::string& text, PerceptionPose* out);

struct EvaluationOptions {
  double context_period_s = 0.1;  // terrain sampling period (s)
  double patch_m = 0.08;          // elevation grid patch (thesis 3.5)
  double roi_margin_m = 0.1;      // around the nominal footprint
  double smoothing_s = 1.0;       // sliding window of the configurator's context (thesis 5.3)
  double min_diff_m = 0.02;       // Algorithm 1
  Perception perception = Perception::GroundTruth;
  PerceptionPose perception_pose = PerceptionPose::Truth;
  adaptation::SurfaceMapOptions map;  // cell = patch_m
  // Sensed: each stance foot is a terrain point of this standard deviation (the robot feels the
  // ground under it, where a forward-looking sensor is blind).
  double foot_point_sigma_m = 0.01;
  double map_age_period_s = 1.0;  // how often the map forgets what it has not seen for long
  // ... except within this distance of the robot, which may stand still for minutes over cells
  // no sensor sees (measured: forgetting them cost 2.3 deg of slope_x error on a stalled drc run).
  double map_keep_radius_m = 1.0;
  // Sensed: compute the ground-truth context of the same regions too, for comparison
  // (`ebba perception eval`); it never reaches the experiences or the configurator.
  bool compare_ground_truth = false;
  // The robot's own pose estimate (slip rejection; gravity is set from the world's).
  adaptation::LegOdometryOptions odometry;
};

class EvaluationPipeline {
 public:
  EvaluationPipeline(const RobotDescription& robot, const EvaluationOptions& options = {});

  // One control period after the controller ran. `base` (ground truth) places the ground-truth
  // context's map and, with PerceptionPose::Truth, the sensed one; on the real robot this is
  // the map's localization (thesis 3.2: SLAM). The terrain is read only with
  // Perception::GroundTruth or compare_ground_truth.
  void update(double time_s, double dt, const sim::SensorReadings& sensors,
              const control::WalkingController& controller, const sim::Terrain& terrain,
              const sim::BaseState& base);

  // Sensed perception: one scan of a range sensor (points in the world frame, as cast at the
  // true pose `base`): its returns are placed with the perception pose and go into the map.
  void addScan(const sim::RangeScan& scan, const RangeSensorSpec& spec, const sim::BaseState& base);
  const adaptation::SurfaceMap& surfaceMap() const { return map_; }
  const adaptation::LegOdometry& odometry() const { return odometry_; }
  // The base pose the sensed map is built with (robot frame -> world).
  Eigen::Isometry3d perceptionPose(const sim::BaseState& base) const;
  // compare_ground_truth: the ground-truth context of the region of liveContext (NaN before).
  const adaptation::ContextValues& groundTruthContext() const { return truth_z_; }
  // Map updates: scans inserted, points inserted, and the CPU time they took.
  long long scansInserted() const { return scans_; }
  long long pointsInserted() const { return points_; }
  double mapUpdateSeconds() const { return map_update_s_; }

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
  // Every completed step cycle, evaluated or discarded (its behavior changed), and the features
  // of the latest one: what the robot did, for scoring a run whose behavior keeps changing.
  long long cyclesCompleted() const { return cycles_ + discarded_; }
  const adaptation::PerformanceValues& lastCyclePerformance() const { return last_cycle_p_; }
  void reset();

 private:
  ElevationGrid sampleMap(const sim::Terrain& terrain, const Eigen::Vector2d& centre, double yaw,
                          double length, double width) const;
  // The stance feet as terrain points, and the traversable surface's reference height.
  void addFootPoints(double time_s, const Eigen::Isometry3d& pose);
  ElevationGrid sampleSensed(const Eigen::Isometry3d& pose, const Eigen::Vector2d& centre,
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
  adaptation::PerformanceValues last_cycle_p_;
  // Sensed perception.
  adaptation::SurfaceMap map_;
  adaptation::LegOdometry odometry_;
  adaptation::TraversableOptions traversable_;
  bool odometry_started_ = false;
  double feet_z_ = 0.0;  // the stance feet's mean height (perception pose), for the filter
  double next_age_time_ = 0.0;
  adaptation::ContextValues truth_z_{};
  long long scans_ = 0, points_ = 0;
  double map_update_s_ = 0.0;
};

}  // namespace ebba::app
