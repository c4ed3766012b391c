// Station: owns the simulation, the walking control and the self-evaluation and advances them
// together in one step(): the control runs every control period between physics steps, copying
// sensors to the control and joint targets back, as a robot driver would. Commands from other
// threads go through a thread-safe queue and apply at step boundaries. Recording, scoring, the
// configurators and the mode belong to the Session that owns a Station (session.h).
// Threads: everything is owned by the station thread (the one that calls step()), except post()
// and the published snapshot()/state(), which any thread may call.
#pragma once

#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "app/station/evaluation_pipeline.h"
#include "app/station/scenario.h"
#include "control/trajectory_follower.h"
#include "control/velocity_helper.h"
#include "control/walking_controller.h"
#include "sim/simulation.h"

namespace ebba::app {

struct StationOptions {
  sim::SimulationOptions sim;
  control::ControllerOptions control;
  // The trajectory follower's top forward speed (m/s). Unset: the robot's (robot.yaml `follower:
  // max_velocity_x`; the hexapod's 0.15 m/s is the thesis' follower's, 5.3.1). The follower's
  // other limits are the thesis' (control::FollowerOptions); Station::follower().options() has
  // the ones in force, this speed resolved.
  std::optional<double> follow_max_velocity_x;
  EvaluationOptions evaluation;
  double snapshot_period_s = 0.01;  // render snapshot refresh (sim time)
  // Follower commands are quantized so that the behavior stays constant between changes
  // (experiences need whole step cycles of one behavior).
  double follow_vx_step = 0.02;       // m/s
  double follow_vrot_step_deg = 2.0;  // deg/s
  // A follower command is held at least this many step cycles (plus the blend), so that its
  // behavior can be evaluated before the next correction (the thesis' operators were told the
  // same, 4.4.2): while experiences are evaluated for keeping (Station::setEvaluating: recording,
  // learning).
  double follow_hold_cycles = 2.0;
  // The same while nothing is kept (an autonomous run without learning, a fixed behavior
  // walked for its score): the heading loop is tighter. Unset: the robot's (robot.yaml
  // `follower: hold_cycles`, 0.5 unless it declares another). Measured on `indoor` and
  // `outdoor` with the case-based hexapod (README, ebba run): at 2 cycles it strayed 0.4 m off
  // the path onto the edges of the 35 deg ramps and fell 5 times in 10 runs, at 0.5 cycles
  // none; the quadruped on `drc` fell 6 times in 5 runs at 0.5 and once at 2, and declares 2.
  std::optional<double> follow_hold_driving_cycles;
  // The base body resting on the terrain this long counts as a failure (a brush does not).
  double belly_contact_s = 0.5;
  // A failure (tip-over, or leaving the track's bounds) sets the robot back, standing, to the
  // nearest path point, as the thesis' operators were (4.4.2, 5.3.1). Off: the robot stays
  // where it fell (ebba walk reports the raw falls).
  bool reset_on_failure = true;
  // Sensed perception: the snapshots carry the surface map and the sensors' latest rays for the
  // 3D view (sim::MapOverlay, sim::RayOverlay); the map is redrawn at most every
  // map_overlay_period_s of simulated time. Off (the CLI): nothing is copied.
  bool perception_overlays = false;
  double map_overlay_period_s = 0.5;
};

// The walking controller's options beyond the thesis, as the reports of walk, run and
// fixed-vs-adaptive give them: {edr_inhibition, lift_guard_s, lift_guard_margin} and, where
// they are not those of keylessController(), attitude_gain and gravity_com_rate.
nlohmann::json controllerJson(const control::ControllerOptions& o);

// The controller that stored pairs and runs without a controller in their keys walked with:
// the thesis' controller with the feedback gains as they were before they were options
// (attitude gain 0.25, COM feedback 1/s). A generated pair or an experiment's run names its
// controller where it is not this one, so that what was stored under the former default
// attitude gain is never taken for a walk with today's (0).
control::ControllerOptions keylessController();

// The controller as a stored key's "controller" entry: controllerJson(o), or null where o walks as
// keylessController() does (a key without a controller stands for that one).
nlohmann::json controllerKey(const control::ControllerOptions& o);

// The physics a run simulated at, as the reports give them: {step_s, iterations, stepper,
// servo_damping, sor, warm_start, sweep_order}.
nlohmann::json physicsJson(const sim::PhysicsParams& p);

// Where the robot is and what happened to it (ground truth: for scoring, not for control).
struct StationStatus {
  double time_s = 0.0;
  sim::BaseState base;
  int falls = 0;        // tip-overs
  int failures = 0;     // tip-overs and bounds exits that set the robot back (5.3.1)
  bool tipped = false;  // tipped over now (attitude beyond the limits, or the belly down)
  bool following = false;
  bool path_done = false;
  control::VelocityCommand command;  // the velocity command in force
};

// What the GUI shows of the Station, copied at every snapshot (thread-safe to read).
struct StationState {
  double time_s = 0.0;
  control::Behavior applied, commanded;
  bool blending = false;
  adaptation::Performance live_p{};
  adaptation::Context live_z{}, ahead_z{};
  StationStatus status;
  long long experiences_evaluated = 0;
  std::optional<adaptation::Experience> last_experience;
  std::vector<Eigen::Vector3d> support_polygon;  // stance feet, world frame (for the 3D view)
};

class Station {
 public:
  using Command = std::function<void(Station&)>;

  explicit Station(const Scenario& scenario, const StationOptions& options = {});

  // Thread-safe: queue a command; it runs inside the next step(), before the physics.
  void post(Command command);
  // Applies queued commands, runs the control when a control period starts, and advances one
  // physics step. Returns false once the physics diverged (the station then stays stopped).
  bool step();
  // Steps for `seconds` of simulated time; false if the physics diverged.
  bool run(double seconds);

  // --- called from the station thread (inside commands, or by the CLI that owns it) ---
  // The behavior as commanded by the operator or the configurator (the interpolator blends).
  std::vector<control::ClampReport> setBehavior(const control::Behavior& b);
  // Manual driving: velocity command through the inverse of eq. 3.9; zero stops (stop logic).
  std::vector<control::ClampReport> setVelocity(const control::VelocityCommand& v);
  void setFollowPath(bool on);
  // Whether the experiences evaluated now are kept (recorded or learned): the follower's commands
  // are then held follow_hold_cycles, else follow_hold_driving_cycles. True from the start.
  void setEvaluating(bool on) { evaluating_ = on; }
  bool evaluating() const { return evaluating_; }
  // The hold of the follower's commands in force (s): the hold in cycles of the applied t_cycle,
  // plus the blend.
  double followHold() const;
  // The hold in step cycles in force: follow_hold_cycles while evaluating, else the driving one
  // (the option's or the robot's).
  double followHoldCycles() const;
  // A configurator chooses the behavior (autonomous modes): velocity commands then set only the
  // command and the walking state, not the step lengths (the configurator's choice stands).
  void setConfiguratorDrives(bool on);
  bool configuratorDrives() const { return configurator_drives_; }
  void stop();
  // Sets the robot back, standing, at the path point closest to it (after a failure).
  void resetToNearestPathPoint();
  // Sets the robot back, standing, at the track's start, with the path's progress cleared: the
  // start of a new attempt at the track (path following stays as it was).
  void restartAtStart();

  double time() const { return sim_->time(); }
  bool diverged() const { return sim_->diverged(); }
  sim::Simulation& simulation() { return *sim_; }
  const sim::Simulation& simulation() const { return *sim_; }
  control::WalkingController& controller() { return *controller_; }
  const control::WalkingController& controller() const { return *controller_; }
  const control::TrajectoryFollower& follower() const { return *follower_; }
  const Scenario& scenario() const { return scenario_; }
  const StationStatus& status() const { return status_; }
  const StationOptions& options() const { return options_; }
  // Physics steps per control period.
  int controlEvery() const { return control_every_; }
  // Listeners run on the station thread in the order they were added; the id removes one
  // (from the station thread, not from inside a listener).
  using ListenerId = long long;
  // Called after every control period: hooks for scoring, configurators, views.
  ListenerId addControlListener(std::function<void(Station&)> f);
  // Called for every evaluated step cycle, with robot and track filled in.
  using ExperienceListener = std::function<void(Station&, const adaptation::Experience&)>;
  ListenerId addExperienceListener(ExperienceListener f);
  void removeListener(ListenerId id);
  const EvaluationPipeline& evaluation() const { return *evaluation_; }
  const std::optional<adaptation::Experience>& lastExperience() const { return last_experience_; }
  long long experiencesEvaluated() const { return evaluation_->cyclesEvaluated(); }

  // Thread-safe: the latest published render snapshot (never null after construction).
  std::shared_ptr<const sim::Snapshot> snapshot() const;
  // Publishes the current state now (the runner does so when it pauses).
  void publishSnapshot();
  // Thread-safe: the state published with the latest snapshot.
  std::shared_ptr<const StationState> state() const;

 private:
  void controlStep();
  bool checkTipOver();
  void updatePerceptionOverlays();

  Scenario scenario_;
  StationOptions options_;
  std::unique_ptr<sim::Simulation> sim_;
  std::unique_ptr<control::WalkingController> controller_;
  std::unique_ptr<control::TrajectoryFollower> follower_;
  std::vector<std::pair<ListenerId, std::function<void(Station&)>>> listeners_;
  std::vector<std::pair<ListenerId, ExperienceListener>> experience_listeners_;
  ListenerId next_listener_id_ = 1;
  std::unique_ptr<EvaluationPipeline> evaluation_;
  // Perception::Sensed: the robot's range sensors, scanned after each physics step.
  std::unique_ptr<sim::RangeSensors> range_sensors_;
  // perception_overlays: the latest scan of each sensor, and the overlays built from them and
  // from the map (shared with every snapshot until rebuilt).
  std::vector<sim::RangeScan> last_scans_;
  bool scans_changed_ = false;
  std::shared_ptr<const sim::MapOverlay> map_overlay_;
  std::shared_ptr<const sim::RayOverlay> ray_overlay_;
  double map_overlay_time_ = -1e9;
  long long map_overlay_points_ = -1;
  std::optional<adaptation::Experience> last_experience_;
  control::Behavior manual_behavior_;  // the operator's behavior (velocity parts set by commands)
  control::VelocityCommand applied_velocity_;
  bool configurator_drives_ = false;
  bool evaluating_ = true;
  StationStatus status_;
  int control_every_ = 10;
  long long physics_steps_ = 0;
  bool was_tipped_ = false;
  double belly_time_ = 0.0;
  double follow_changed_at_ = -1e9;  // sim time of the last follower command change  // how long
                                     // the base body has touched the terrain (s)
  control::ControlInput input_;
  mutable std::mutex queue_mutex_;
  std::vector<Command> queue_;
  mutable std::mutex snapshot_mutex_;
  std::shared_ptr<const sim::Snapshot> snapshot_;
  std::shared_ptr<const StationState> state_;
  double next_snapshot_time_ = 0.0;
};

}  // namespace ebba::app
