#include "app/station/evaluation_pipeline.h"

#include "control/velocity_helper.h"
#include "core/rotation.h"

#include <time.h>

#include <cmath>
#include <limits>

namespace ebba::app {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Isometry3d isometry(const sim::BaseState& b) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = b.orientation.normalized().toRotationMatrix();
  t.translation() = b.position;
  return t;
}

// CPU time of the calling thread (s): the map's cost, whatever else the machine runs.
double threadSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

adaptation::SurfaceMapOptions mapOptions(const EvaluationOptions& o) {
  adaptation::SurfaceMapOptions m = o.map;
  m.cell = o.patch_m;  // one map cell per context patch (thesis 3.5: 8 cm, the foot's size)
  return m;
}

}  // namespace

const char* perceptionName(Perception p) {
  return p == Perception::Sensed ? "sensed" : "ground-truth";
}

const char* perceptionPoseName(PerceptionPose p) {
  return p == PerceptionPose::Odometry ? "odometry" : "truth";
}

bool parsePerception(const std::string& text, Perception* out) {
  if (text == "sensed") {
    *out = Perception::Sensed;
  } else if (text == "ground-truth") {
    *out = Perception::GroundTruth;
  } else {
    return false;
  }
  return true;
}

bool parsePerceptionPose(const std::string& text, PerceptionPose* out) {
  if (text == "odometry") {
    *out = PerceptionPose::Odometry;
  } else if (text == "truth") {
    *out = PerceptionPose::Truth;
  } else {
    return false;
  }
  return true;
}

EvaluationPipeline::EvaluationPipeline(const RobotDescription& robot,
                                       const EvaluationOptions& options)
    : options_(options),
      evaluator_(robot,
                 [] {
                   // The IMU's absolute orientation is noisy per sample; its yaw difference over
                   // one control period is mostly noise. The gyro alone gives the turn rate.
                   adaptation::PerformanceOptions o;
                   o.gyro_yaw_weight = 1.0;
                   return o;
                 }()),
      ahead_(options.smoothing_s),
      map_(mapOptions(options)),
      odometry_(Eigen::Isometry3d::Identity(), options.odometry) {
  context_options_.min_diff = options_.min_diff_m;
  const auto schema = control::BehaviorSchema::fromRobot(robot);
  context_options_.max_step_height = schema.limits(control::Param::step_length_z).max;
  // The traversable surface (3.5) "considering the height of the robot and its maximum step
  // height": up by at most the highest step the gait can lift a foot, down by half as much
  // again, and room for the body at its highest plus 5 cm above a surface.
  traversable_.max_step_up = context_options_.max_step_height;
  traversable_.max_step_down = 1.5 * context_options_.max_step_height;
  traversable_.robot_height = schema.limits(control::Param::body_shift_z).max + 0.05;
  truth_z_ = {kNaN, kNaN, kNaN, kNaN};
}

double EvaluationPipeline::motionDirection(double vx, double vy) {
  // Standing or turning on the spot has no direction of motion: the robot's front is where it
  // will walk next (the thesis' default, forward).
  if (std::hypot(vx, vy) < 1e-4) return 0.0;
  return std::atan2(vy, vx);
}

void EvaluationPipeline::reset() {
  evaluator_.reset();
  cycle_context_.reset();
  ahead_.reset();
  pending_.reset();
  // Set back at a known place (the start, a path point): the odometry starts again from the
  // pose the robot is put at. The map stays: the terrain did not change.
  odometry_started_ = false;
}

Eigen::Isometry3d EvaluationPipeline::perceptionPose(const sim::BaseState& base) const {
  if (options_.perception_pose == PerceptionPose::Odometry && odometry_started_) {
    return odometry_.pose();
  }
  return isometry(base);
}

void EvaluationPipeline::addScan(const sim::RangeScan& scan, const RangeSensorSpec& spec,
                                 const sim::BaseState& base) {
  const double t0 = threadSeconds();
  // The simulator cast the rays from the true pose; the robot places their points where it
  // believes it is (the same sensor pose relative to its body).
  const Eigen::Isometry3d correction = perceptionPose(base) * isometry(base).inverse();
  for (size_t i = 0; i < scan.points.size(); ++i) {
    if (!scan.hit[i]) continue;
    const double sigma = spec.noise_sigma_m + spec.noise_sigma_per_m * scan.range[i];
    map_.insert(correction * scan.points[i], sigma * sigma, scan.time_s);
    ++points_;
  }
  ++scans_;
  map_update_s_ += threadSeconds() - t0;
}

void EvaluationPipeline::addFootPoints(double time_s, const Eigen::Isometry3d& pose) {
  const double t0 = threadSeconds();
  double sum = 0.0, lowest = 1e300;
  int n = 0;
  for (size_t l = 0; l < sample_.foot_pos.size(); ++l) {
    const Eigen::Vector3d p =
        pose * sample_.foot_pos[l] - Eigen::Vector3d(0, 0, sample_.foot_radius);
    lowest = std::min(lowest, p.z());
    if (l >= sample_.contact.size() || !sample_.contact[l]) continue;
    map_.insert(p, options_.foot_point_sigma_m * options_.foot_point_sigma_m, time_s);
    sum += p.z();
    ++n;
  }
  // Where the robot stands: its stance feet, or with none on the ground its lowest foot.
  if (n > 0) {
    feet_z_ = sum / n;
  } else if (lowest < 1e300) {
    feet_z_ = lowest;
  }
  map_update_s_ += threadSeconds() - t0;
}

ElevationGrid EvaluationPipeline::sampleSensed(const Eigen::Isometry3d& pose,
                                               const Eigen::Vector2d& centre, double length,
                                               double width) const {
  const Eigen::Vector3d from(pose.translation().x(), pose.translation().y(), feet_z_);
  return map_.sampleTraversable(from, centre, yawOf(pose), length, width, options_.patch_m,
                                traversable_);
}

ElevationGrid EvaluationPipeline::sampleMap(const sim::Terrain& terrain,
                                            const Eigen::Vector2d& centre, double yaw,
                                            double length, double width) const {
  return terrain.sample(centre, yaw, length, width, options_.patch_m);
}

void EvaluationPipeline::update(double time_s, double dt, const sim::SensorReadings& sensors,
                                const control::WalkingController& controller,
                                const sim::Terrain& terrain, const sim::BaseState& base) {
  // Performance (3.4): the robot's own sensors and kinematic model only.
  sample_.time_s = time_s;
  sample_.dt = dt;
  sample_.q = sensors.joint_position;
  sample_.dq = sensors.joint_velocity;
  sample_.tau = sensors.joint_torque;
  sample_.foot_force = sensors.foot_force;
  sample_.orientation = sensors.imu.orientation;
  sample_.gyro = sensors.imu.angular_velocity;
  sample_.accel = sensors.imu.linear_acceleration;
  sample_.delta_velocity = sensors.imu.delta_velocity;
  sample_.delta_angle = sensors.imu.delta_angle;
  fillKinematics(controller.kinematics(), sample_);
  sample_.contact.resize(controller.legs().size());
  for (size_t l = 0; l < controller.legs().size(); ++l) {
    sample_.contact[l] = controller.legs()[l].contact;
  }
  evaluator_.add(sample_);
  instant_terms_ = evaluator_.powerTerms(sample_);
  instant_power_ = instant_terms_.total();
  // Live values: the running evaluation cycle so far (a single sample is mostly sensor noise).
  live_p_ = evaluator_.cycleSoFar();

  // The robot's own pose estimate runs whatever the perception: it costs little and is
  // reported (perception eval, drift).
  if (!odometry_started_) {
    odometry_.reset(isometry(base));
    odometry_started_ = true;
  }
  odometry_.update(sample_);
  const bool sensed = options_.perception == Perception::Sensed;
  if (sensed) {
    addFootPoints(time_s, perceptionPose(base));
    if (time_s >= next_age_time_) {
      next_age_time_ = time_s + options_.map_age_period_s;
      const Eigen::Isometry3d pose = perceptionPose(base);
      map_.age(time_s, pose.translation().head<2>(), options_.map_keep_radius_m);
    }
  }

  // State context (3.5): the terrain beneath the robot (for the experience) and ahead of it
  // over the next step cycle (for the configurator), in the heading frame.
  if (time_s >= next_context_time_) {
    next_context_time_ = time_s + options_.context_period_s;
    const control::Behavior& b = controller.appliedBehavior();
    const double length = b[control::Param::step_base_x] + 2.0 * options_.roi_margin_m;
    const double width = b[control::Param::step_base_y] + 2.0 * options_.roi_margin_m;
    // Algorithm 1 looks for the step the robot walks into: its neighbour relation follows the
    // direction of the commanded motion in the heading frame (backwards, sideways), and the
    // region ahead lies in that direction too.
    const control::VelocityCommand v = control::theoreticalVelocity(b);
    context_options_.motion_direction = motionDirection(v.vx, v.vy);
    const double ahead = std::max(0.25, std::hypot(v.vx, v.vy) * b[control::Param::t_cycle]);
    // The regions around a pose: beneath it and `ahead` along the direction of motion.
    auto regions = [&](double yaw, const Eigen::Vector2d& here) {
      const double dir = yaw + context_options_.motion_direction;
      return std::make_pair(
          here, Eigen::Vector2d(here + ahead * Eigen::Vector2d(std::cos(dir), std::sin(dir))));
    };
    const double true_yaw = base.rpy().z();
    const auto truth = regions(true_yaw, base.position.head<2>());
    adaptation::ContextValues z_ahead;
    if (sensed) {
      const Eigen::Isometry3d pose = perceptionPose(base);
      const auto r = regions(yawOf(pose), pose.translation().head<2>());
      live_z_ =
          adaptation::estimateContext(sampleSensed(pose, r.first, length, width), context_options_);
      z_ahead = adaptation::estimateContext(sampleSensed(pose, r.second, length, width),
                                            context_options_);
      if (options_.compare_ground_truth) {
        truth_z_ = adaptation::estimateContext(
            sampleMap(terrain, truth.first, true_yaw, length, width), context_options_);
      }
    } else {
      live_z_ = adaptation::estimateContext(
          sampleMap(terrain, truth.first, true_yaw, length, width), context_options_);
      z_ahead = adaptation::estimateContext(
          sampleMap(terrain, truth.second, true_yaw, length, width), context_options_);
      truth_z_ = live_z_;
    }
    cycle_context_.addContext(live_z_.toArray());
    ahead_.add(time_s, z_ahead);
  }

  // Evaluation trigger (4.3): a completed step cycle with one constant behavior.
  if (controller.completedCycles() != last_cycle_count_) {
    last_cycle_count_ = controller.completedCycles();
    const adaptation::PerformanceValues p = evaluator_.finishCycle();
    last_cycle_p_ = p;
    const adaptation::Context z = cycle_context_.context();
    cycle_context_.reset();
    const double duration = time_s - cycle_start_time_;
    cycle_start_time_ = time_s;
    bool finite = true;
    for (double v : p.toArray()) finite = finite && std::isfinite(v);
    for (double v : z) finite = finite && std::isfinite(v);
    if (controller.lastCycleConstant() && finite) {
      adaptation::Experience e;
      e.b = controller.appliedBehavior();
      e.z = z;
      e.p = p.toArray();
      e.sim_time = time_s;
      e.cycle_duration = duration;
      pending_ = e;
      ++cycles_;
    } else {
      ++discarded_;
    }
  }
}

std::optional<adaptation::Experience> EvaluationPipeline::takeExperience() {
  std::optional<adaptation::Experience> e;
  e.swap(pending_);
  return e;
}

}  // namespace ebba::app
