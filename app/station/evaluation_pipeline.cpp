#include "app/station/evaluation_pipeline.h"

#include "control/velocity_helper.h"

#include <cmath>

namespace ebba::app {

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
      ahead_(options.smoothing_s) {
  context_options_.min_diff = options_.min_diff_m;
  const auto schema = control::BehaviorSchema::fromRobot(robot);
  context_options_.max_step_height = schema.limits(control::Param::step_length_z).max;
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

  // State context (3.5): the terrain beneath the robot (for the experience) and ahead of it
  // over the next step cycle (for the configurator), in the heading frame.
  if (time_s >= next_context_time_) {
    next_context_time_ = time_s + options_.context_period_s;
    const control::Behavior& b = controller.appliedBehavior();
    const double yaw = base.rpy().z();
    const double length = b[control::Param::step_base_x] + 2.0 * options_.roi_margin_m;
    const double width = b[control::Param::step_base_y] + 2.0 * options_.roi_margin_m;
    const Eigen::Vector2d here = base.position.head<2>();
    // Algorithm 1 looks for the step the robot walks into: its neighbour relation follows the
    // direction of the commanded motion in the heading frame (backwards, sideways), and the
    // region ahead lies in that direction too.
    const control::VelocityCommand v = control::theoreticalVelocity(b);
    context_options_.motion_direction = motionDirection(v.vx, v.vy);
    const double dir = yaw + context_options_.motion_direction;
    const Eigen::Vector2d towards(std::cos(dir), std::sin(dir));
    live_z_ =
        adaptation::estimateContext(sampleMap(terrain, here, yaw, length, width), context_options_);
    cycle_context_.addContext(live_z_.toArray());
    const double ahead = std::max(0.25, std::hypot(v.vx, v.vy) * b[control::Param::t_cycle]);
    const adaptation::ContextValues z = adaptation::estimateContext(
        sampleMap(terrain, here + ahead * towards, yaw, length, width), context_options_);
    ahead_.add(time_s, z);
  }

  // Evaluation trigger (4.3): a completed step cycle with one constant behavior.
  if (controller.completedCycles() != last_cycle_count_) {
    last_cycle_count_ = controller.completedCycles();
    const adaptation::PerformanceValues p = evaluator_.finishCycle();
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
