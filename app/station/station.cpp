#include "app/station/station.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "core/units.h"

namespace ebba::app {

nlohmann::json physicsJson(const sim::PhysicsParams& p) {
  return {{"step_s", p.step_s},
          {"iterations", p.iterations},
          {"stepper", p.stepper == sim::Stepper::Exact ? "exact" : "quickstep"},
          {"servo_damping", p.servo_damping},
          {"sor", p.sor_w},
          {"warm_start", p.warm_start},
          {"sweep_order", p.sweep_order == sim::SweepOrder::Trunk ? "trunk" : "creation"}};
}

control::ControllerOptions keylessController() {
  control::ControllerOptions o;
  o.attitude_gain = 0.25;
  o.gravity_com_rate = 1.0;
  return o;
}

nlohmann::json controllerKey(const control::ControllerOptions& o) {
  const nlohmann::json j = controllerJson(o);
  return j == controllerJson(keylessController()) ? nlohmann::json(nullptr) : j;
}

nlohmann::json controllerJson(const control::ControllerOptions& o) {
  nlohmann::json j = {{"edr_inhibition", control::edrInhibitionName(o.edr_inhibition)},
                      {"lift_guard_s", o.lift_guard_s},
                      {"lift_guard_margin", o.lift_guard_margin}};
  // The two feedback gains came later: named only where they differ from the values walked
  // before they were options, so that the pair keys of libraries generated before them (which
  // hold this object) stay the same. Today's default attitude gain (0) is named.
  const control::ControllerOptions d = keylessController();
  if (o.attitude_gain != d.attitude_gain) j["attitude_gain"] = o.attitude_gain;
  if (o.gravity_com_rate != d.gravity_com_rate) j["gravity_com_rate"] = o.gravity_com_rate;
  return j;
}

Station::Station(const Scenario& scenario, const StationOptions& options)
    : scenario_(scenario), options_(options) {
  sim_ = std::make_unique<sim::Simulation>(scenario_.robot, scenario_.track, options_.sim);
  const double dt = sim_->world().params().step_s;
  control_every_ = std::max(1, static_cast<int>(std::lround(options_.control.period_s / dt)));
  options_.control.period_s = control_every_ * dt;
  controller_ = std::make_unique<control::WalkingController>(*scenario_.robot, options_.control);
  control::FollowerOptions follow;
  follow.max_velocity_x =
      options_.follow_max_velocity_x.value_or(scenario_.robot->follow_max_velocity_x);
  follower_ = std::make_unique<control::TrajectoryFollower>(scenario_.track->path, follow);
  options_.evaluation.odometry.gravity = sim_->world().params().gravity;
  evaluation_ = std::make_unique<EvaluationPipeline>(*scenario_.robot, options_.evaluation);
  if (options_.evaluation.perception == Perception::Sensed) {
    if (scenario_.robot->range_sensors.empty()) {
      throw InputError(scenario_.robot->yaml_file, 0,
                       "--perception sensed: the robot has no range sensors (sensors.range); "
                       "use --perception ground-truth or declare a sensor");
    }
    range_sensors_ = std::make_unique<sim::RangeSensors>(*sim_, options_.sim.seed);
    if (options_.perception_overlays) last_scans_.resize(range_sensors_->size());
  }
  manual_behavior_ = controller_->schema().defaults();
  input_.joint_position = scenario_.robot->stand_pose;
  status_.base = sim_->robot().groundTruth();
  publishSnapshot();
}

void Station::post(Command command) {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  queue_.push_back(std::move(command));
}

std::vector<control::ClampReport> Station::setBehavior(const control::Behavior& b) {
  manual_behavior_ = b;
  // Keep the velocity command in force: the step lengths follow it for the new timing.
  const bool hasCommand =
      applied_velocity_.vx != 0.0 || applied_velocity_.vy != 0.0 || applied_velocity_.vrot != 0.0;
  if (hasCommand) {
    manual_behavior_ = control::behaviorForVelocity(b, applied_velocity_, controller_->schema());
  }
  return controller_->setBehavior(manual_behavior_);
}

std::vector<control::ClampReport> Station::setVelocity(const control::VelocityCommand& v) {
  applied_velocity_ = v;
  status_.command = v;
  std::vector<control::ClampReport> report;
  manual_behavior_ =
      control::behaviorForVelocity(manual_behavior_, v, controller_->schema(), &report);
  // A configurator that drives chooses the step lengths itself (for the new command).
  if (!configurator_drives_) controller_->setBehavior(manual_behavior_);
  controller_->setWalking(v.vx != 0.0 || v.vy != 0.0 || v.vrot != 0.0);
  return report;
}

void Station::setFollowPath(bool on) {
  status_.following = on;
  if (!on) setVelocity({});
}

void Station::stop() {
  status_.following = false;
  setVelocity({});
}

void Station::setConfiguratorDrives(bool on) {
  // Back in the operator's hands, the behavior that runs is the operator's to change.
  if (configurator_drives_ && !on) manual_behavior_ = controller_->commandedBehavior();
  configurator_drives_ = on;
}

void Station::resetToNearestPathPoint() {
  const sim::BaseState b = sim_->robot().groundTruth();
  const control::PathProgress p = follower_->project(b.position.head<2>());
  sim_->placeRobot(p.closest.x(), p.closest.y(), p.heading);
  controller_->reset();
  evaluation_->reset();
  input_.joint_position = scenario_.robot->stand_pose;
  was_tipped_ = false;
  belly_time_ = 0.0;
  // The command held from before the failure was meant for where the robot was (off the path,
  // turning back to it): set back onto the path, the follower's next command is taken at once
  // (it had kept turning a robot placed on the path, heading along it, away from it again).
  follow_changed_at_ = -1e9;
}

void Station::restartAtStart() {
  sim_->placeRobotAtStart();
  // The follower remembers how far along the path it got: a new one starts from the beginning.
  const control::FollowerOptions follow = follower_->options();
  follower_ = std::make_unique<control::TrajectoryFollower>(scenario_.track->path, follow);
  follow_changed_at_ = -1e9;
  controller_->reset();
  evaluation_->reset();
  input_.joint_position = scenario_.robot->stand_pose;
  was_tipped_ = false;
  belly_time_ = 0.0;
  status_.base = sim_->robot().groundTruth();
  status_.path_done = false;
  status_.tipped = false;
  // Standing at the start: the next follower command (or the operator's) sets it walking.
  setVelocity({});
  publishSnapshot();
}

double Station::followHoldCycles() const {
  return evaluating_
             ? options_.follow_hold_cycles
             : options_.follow_hold_driving_cycles.value_or(scenario_.robot->follow_hold_cycles);
}

double Station::followHold() const {
  return followHoldCycles() * controller_->appliedBehavior()[control::Param::t_cycle] +
         options_.control.blend_time_s;
}

bool Station::checkTipOver() {
  const sim::BaseState& b = status_.base;
  const Eigen::Vector3d rpy = b.rpy() * rad2deg(1.0);
  const auto& r = *scenario_.robot;
  belly_time_ = sim_->robot().bodyTouchesGround() ? belly_time_ + options_.control.period_s : 0.0;
  return std::fabs(rpy.x()) > r.max_roll_deg || std::fabs(rpy.y()) > r.max_pitch_deg ||
         belly_time_ >= options_.belly_contact_s;
}

void Station::controlStep() {
  status_.base = sim_->robot().groundTruth();
  if (status_.following) {
    const double yaw = status_.base.rpy().z();
    const double hold = followHold();
    follower_->setCommandHold(hold);  // commands are held this long: keeps the heading loop stable
    control::VelocityCommand c = follower_->command(status_.base.position.head<2>(), yaw);
    status_.path_done = follower_->done();
    // Quantized so that the behavior only changes when the command really does, on grids that
    // hold the follower's limits: its top speed is commanded when the target point lies ahead
    // (5.3.1), and never more.
    const control::FollowerOptions& fo = follower_->options();
    c.vx = control::quantizeToLimit(c.vx, options_.follow_vx_step, fo.max_velocity_x);
    c.vrot = control::quantizeToLimit(c.vrot, deg2rad(options_.follow_vrot_step_deg),
                                      deg2rad(fo.max_velocity_rot_deg));
    const bool stopping = c.vx == 0.0 && c.vrot == 0.0;
    if ((c.vx != applied_velocity_.vx || c.vrot != applied_velocity_.vrot ||
         c.vy != applied_velocity_.vy) &&
        (sim_->time() - follow_changed_at_ >= hold || stopping)) {
      setVelocity(c);
      follow_changed_at_ = sim_->time();
    }
  }
  // The robot driver: sensors to the control, joint targets back.
  const sim::SensorReadings& s = sim_->robot().sensors();
  input_.joint_position = s.joint_position;
  input_.foot_force = s.foot_force;
  input_.orientation = s.imu.orientation;
  sim_->robot().setJointTargets(controller_->update(input_));

  const bool tipped = checkTipOver();
  status_.tipped = tipped;
  if (tipped && !was_tipped_) ++status_.falls;
  was_tipped_ = tipped;
  const Eigen::Vector3d& p = status_.base.position;
  const bool out = !scenario_.track->bounds.contains(p.x(), p.y());
  if (options_.reset_on_failure && (tipped || out)) {
    ++status_.failures;
    resetToNearestPathPoint();
    status_.base = sim_->robot().groundTruth();
  }

  // Self-evaluation (thesis 3.4, 3.5, 4.3): an experience per evaluated step cycle. A cycle in
  // which the robot tipped over is no experience of its behavior's normal performance, but it
  // is one of its failure: it is kept.
  evaluation_->update(sim_->time(), options_.control.period_s, s, *controller_, sim_->terrain(),
                      status_.base);
  if (auto e = evaluation_->takeExperience()) {
    e->robot = scenario_.robot->name;
    e->track = scenario_.track->name;
    last_experience_ = *e;
    for (auto& [id, f] : experience_listeners_) f(*this, *e);
  }
  for (auto& [id, f] : listeners_) f(*this);
}

Station::ListenerId Station::addControlListener(std::function<void(Station&)> f) {
  listeners_.emplace_back(next_listener_id_, std::move(f));
  return next_listener_id_++;
}

Station::ListenerId Station::addExperienceListener(ExperienceListener f) {
  experience_listeners_.emplace_back(next_listener_id_, std::move(f));
  return next_listener_id_++;
}

void Station::removeListener(ListenerId id) {
  auto drop = [id](auto& v) {
    v.erase(std::remove_if(v.begin(), v.end(), [id](const auto& e) { return e.first == id; }),
            v.end());
  };
  drop(listeners_);
  drop(experience_listeners_);
}

bool Station::step() {
  std::vector<Command> pending;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    pending.swap(queue_);
  }
  for (auto& c : pending) c(*this);
  if (sim_->diverged()) return false;
  if (physics_steps_ % control_every_ == 0) controlStep();
  const bool ok = sim_->step();
  ++physics_steps_;
  status_.time_s = sim_->time();
  if (range_sensors_ && ok) {
    std::vector<sim::RangeScan> scans = range_sensors_->poll();
    if (!scans.empty()) {
      const sim::BaseState base = sim_->robot().groundTruth();
      for (sim::RangeScan& scan : scans) {
        evaluation_->addScan(scan, range_sensors_->sensor(scan.sensor).spec(), base);
        if (!last_scans_.empty()) {
          // The scan is not needed after this: moved, not copied, in the step loop.
          last_scans_[static_cast<size_t>(scan.sensor)] = std::move(scan);
          scans_changed_ = true;
        }
      }
    }
  }
  if (sim_->time() >= next_snapshot_time_ || !ok) publishSnapshot();
  return ok;
}

bool Station::run(double seconds) {
  const long long n = std::llround(seconds / sim_->world().params().step_s);
  for (long long i = 0; i < n; ++i) {
    if (!step()) return false;
  }
  return true;
}

void Station::updatePerceptionOverlays() {
  if (scans_changed_) {
    auto rays = std::make_shared<sim::RayOverlay>();
    for (const sim::RangeScan& scan : last_scans_) {
      if (scan.sensor < 0) continue;  // not scanned yet
      sim::RayOverlay::Scan r;
      r.sensor = scan.name;
      r.origin = scan.pose.translation().cast<float>();
      r.ends.reserve(scan.points.size());
      for (const Eigen::Vector3d& p : scan.points) r.ends.push_back(p.cast<float>());
      r.hit = scan.hit;
      rays->scans.push_back(std::move(r));
    }
    ray_overlay_ = std::move(rays);
    scans_changed_ = false;
  }
  const long long points = evaluation_->pointsInserted();
  if (points == map_overlay_points_ ||
      sim_->time() - map_overlay_time_ < options_.map_overlay_period_s) {
    return;
  }
  auto map = std::make_shared<sim::MapOverlay>();
  const adaptation::SurfaceMap& m = evaluation_->surfaceMap();
  map->cell = m.options().cell;
  map->cells = m.cellCount();
  map->patches.reserve(m.patchCount());
  float lo = INFINITY, hi = -INFINITY;
  m.forEachCell([&](const adaptation::CellIndex& c,
                    const std::vector<adaptation::SurfacePatch>& ps) {
    const Eigen::Vector2d centre = m.cellCentre(c);
    for (const adaptation::SurfacePatch& p : ps) {
      const float z = static_cast<float>(p.height);
      map->patches.emplace_back(static_cast<float>(centre.x()), static_cast<float>(centre.y()), z);
      lo = std::min(lo, z);
      hi = std::max(hi, z);
    }
  });
  map->z_min = map->patches.empty() ? 0.0f : lo;
  map->z_max = map->patches.empty() ? 0.0f : hi;
  map_overlay_ = std::move(map);
  map_overlay_time_ = sim_->time();
  map_overlay_points_ = points;
}

void Station::publishSnapshot() {
  auto snap = std::make_shared<sim::Snapshot>(sim_->snapshot());
  if (!last_scans_.empty()) {
    updatePerceptionOverlays();
    snap->map = map_overlay_;
    snap->rays = ray_overlay_;
  }
  std::shared_ptr<const sim::Snapshot> s = std::move(snap);
  auto st = std::make_shared<StationState>();
  st->time_s = sim_->time();
  st->applied = controller_->appliedBehavior();
  st->commanded = controller_->commandedBehavior();
  st->blending = controller_->blending();
  st->live_p = evaluation_->livePerformance().toArray();
  st->live_z = evaluation_->liveContext().toArray();
  st->ahead_z = evaluation_->contextAhead().toArray();
  st->status = status_;
  st->experiences_evaluated = evaluation_->cyclesEvaluated();
  st->last_experience = last_experience_;
  next_snapshot_time_ = sim_->time() + options_.snapshot_period_s;
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  snapshot_ = std::move(s);
  state_ = std::move(st);
}

std::shared_ptr<const StationState> Station::state() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return state_;
}

std::shared_ptr<const sim::Snapshot> Station::snapshot() const {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  return snapshot_;
}

}  // namespace ebba::app
