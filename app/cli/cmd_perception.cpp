// ebba perception eval: how well the sensed state context (range sensors -> multi-level surface
// map -> traversable surface -> thesis 3.5) matches the ground truth of the same regions, while
// the robot follows a track's path with a behavior; and what the map costs.
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/session.h"
#include "core/input_error.h"
#include "core/units.h"

namespace ebba::app {
namespace {

struct EvalRequest {
  std::string robot, track, report, behavior = "default";
  long long seed = 0;
  double max_time = 600.0;
  bool json = false;
  SessionOptions session;
};

EvalRequest parse(const std::vector<std::string>& argv) {
  Args args(argv, "perception eval");
  EvalRequest r;
  r.robot = args.required("robot");
  r.track = args.required("track");
  r.seed = args.integer("seed", 0, 0, (1LL << 53));
  r.max_time = args.num("max-time", 600.0, 1.0, 86400.0);
  r.json = args.flag("json");
  r.report = args.str("report", "");
  r.behavior = args.str("behavior", "default");
  StationOptions& so = r.session.station;
  so.follow_max_velocity_x = maxVelocityArg(args);
  const std::string pose = args.str("perception-pose", "truth");
  if (!parsePerceptionPose(pose, &so.evaluation.perception_pose)) {
    throw InputError("perception eval: --perception-pose must be truth or odometry, got '" + pose +
                     "'");
  }
  so.evaluation.map.max_age_s = args.num("map-max-age", so.evaluation.map.max_age_s, 0.0, 86400.0);
  args.finish();
  if (!args.positional().empty()) {
    throw InputError("perception eval: unexpected argument '" + args.positional().front() + "'");
  }
  so.sim.seed = static_cast<uint64_t>(r.seed);
  so.evaluation.perception = Perception::Sensed;
  so.evaluation.compare_ground_truth = true;
  return r;
}

// Mean absolute error of one context feature over the samples where both values are finite.
struct Mae {
  double sum = 0.0;
  long long n = 0;
  void add(double sensed, double truth) {
    if (!std::isfinite(sensed) || !std::isfinite(truth)) return;
    sum += std::abs(sensed - truth);
    ++n;
  }
  nlohmann::json value() const { return n > 0 ? nlohmann::json(sum / n) : nlohmann::json(); }
};

// What the walk measures every context period: the sensed context against ground truth, the
// true path walked and the odometry's worst drift.
struct Sampler {
  const EvaluationPipeline& eval;
  double period;
  std::array<Mae, adaptation::kContextSize> mae{};
  long long samples = 0, covered = 0;
  double next = 0.0, worst_drift = 0.0, walked = 0.0;
  Eigen::Vector2d last = Eigen::Vector2d::Zero();

  void operator()(const Station& st) {
    if (st.time() < next) return;
    next = st.time() + period;
    const adaptation::Context sensed = eval.liveContext().toArray();
    const adaptation::Context truth = eval.groundTruthContext().toArray();
    bool all = true;
    for (int i = 0; i < adaptation::kContextSize; ++i) {
      mae[i].add(sensed[i], truth[i]);
      all = all && std::isfinite(sensed[i]);
    }
    ++samples;
    if (all) ++covered;
    const sim::BaseState b = st.status().base;
    const double step = (b.position.head<2>() - last).norm();
    if (step < 0.5) walked += step;  // not the jump of a set-back after a failure
    last = b.position.head<2>();
    worst_drift =
        std::max(worst_drift, (eval.odometry().pose().translation() - b.position).head<2>().norm());
  }
};

// The behavior of the walk, applied at once (no blend time) and as the operator's: the
// follower's commands set only its step lengths and turn rate.
void applyBehavior(Session& session, const std::string& file) {
  Station& station = session.station();
  const auto& schema = station.controller().schema();
  control::Behavior behavior = schema.defaults();
  std::vector<control::ClampReport> clamped;
  if (file != "default") behavior = schema.loadPreset(file, &clamped);
  for (const auto& c : clamped) {
    std::cerr << "perception eval: " << c.name << " = " << c.requested
              << " is outside its limits; using " << c.applied << "\n";
  }
  station.controller().setBehaviorImmediately(behavior);
  session.apply(command::SetBehavior{behavior});
}

nlohmann::json report(const EvalRequest& r, const Scenario& sc, const Station& station,
                      const Sampler& m, bool completed) {
  const EvaluationPipeline& eval = station.evaluation();
  const sim::BaseState b = station.status().base;
  const double drift = (eval.odometry().pose().translation() - b.position).head<2>().norm();
  const double time = station.time();
  nlohmann::json out;
  out["robot"] = sc.robot->name;
  out["track"] = sc.track->name;
  out["seed"] = r.seed;
  out["perception_pose"] = perceptionPoseName(r.session.station.evaluation.perception_pose);
  out["behavior"] = r.behavior;
  out["completed"] = completed;
  out["sim_time_s"] = time;
  out["failures"] = station.status().failures;
  out["slope_x_mae_deg"] = m.mae[0].value();
  out["slope_y_mae_deg"] = m.mae[1].value();
  out["obstacle_height_mae_m"] = m.mae[2].value();
  out["roughness_mae"] = m.mae[3].value();
  out["samples"] = m.samples;
  out["coverage"] = m.samples > 0 ? static_cast<double>(m.covered) / m.samples : 0.0;
  const long long scans = eval.scansInserted();
  out["scans"] = scans;
  out["map_update_us_per_scan"] = scans > 0 ? 1e6 * eval.mapUpdateSeconds() / scans : 0.0;
  out["map_update_share"] = time > 0.0 ? eval.mapUpdateSeconds() / time : 0.0;
  out["points_per_s"] = time > 0.0 ? eval.pointsInserted() / time : 0.0;
  out["map_cells"] = eval.surfaceMap().cellCount();
  out["map_patches"] = eval.surfaceMap().patchCount();
  // The odometry's drift since its last (re)start: the start, or the path point of a failure.
  out["odometry_drift_m"] = drift;
  out["odometry_worst_drift_m"] = m.worst_drift;
  out["odometry_yaw_error_deg"] =
      std::remainder(eval.odometry().yaw() - b.rpy().z(), 2.0 * M_PI) * rad2deg(1.0);
  out["walked_m"] = m.walked;
  out["odometry_distance_m"] = eval.odometry().distance();
  out["odometry_drift_per_m"] = m.walked > 0.0 ? drift / m.walked : 0.0;
  // Slip rejection: stance feet left out for disagreeing with the others, and control periods
  // in which all of them slid (against the IMU's prediction) and the IMU carried the position.
  out["odometry_feet_rejected"] = eval.odometry().feetRejected();
  out["odometry_slip_periods"] = eval.odometry().slipPeriods();
  return out;
}

nlohmann::json compute(const EvalRequest& r, bool& diverged) {
  const Scenario sc = loadScenario(r.robot, r.track);
  Session session(sc, r.session);
  applyBehavior(session, r.behavior);
  session.apply(command::FollowPath{true});
  const Station& station = session.station();
  Sampler m{station.evaluation(), r.session.station.evaluation.context_period_s};
  m.next = m.period;
  m.last = station.status().base.position.head<2>();
  const Session::DriveResult res =
      session.drive(r.max_time, true, [&](Session& s) { m(s.station()); });
  diverged = res.diverged;
  return report(r, sc, station, m, res.path_done);
}

int cmdPerceptionEval(const std::vector<std::string>& argv) {
  const EvalRequest r = parse(argv);
  bool diverged = false;
  const nlohmann::json out = compute(r, diverged);
  if (r.json) {
    std::cout << out.dump(2) << std::endl;
  } else {
    auto num = [&](const char* key, const char* unit) {
      const auto& v = out[key];
      std::cout << "  " << key << ": " << (v.is_null() ? std::string("-") : v.dump()) << " " << unit
                << "\n";
    };
    std::cout << "perception eval: " << out["robot"].get<std::string>() << " on "
              << out["track"].get<std::string>() << ", pose "
              << out["perception_pose"].get<std::string>() << ", "
              << (out["completed"].get<bool>() ? "path completed" : "path not completed") << " in "
              << out["sim_time_s"].get<double>() << " s\n";
    num("slope_x_mae_deg", "deg");
    num("slope_y_mae_deg", "deg");
    num("obstacle_height_mae_m", "m");
    num("roughness_mae", "%");
    num("coverage", "(share of samples with every feature sensed)");
    num("map_update_us_per_scan", "us");
    num("map_update_share", "(CPU s per simulated s)");
    num("points_per_s", "");
    num("odometry_drift_m", "m");
    num("odometry_drift_per_m", "");
  }
  if (!r.report.empty()) writeReportFile(r.report, out.dump(2));
  if (diverged) {
    std::cerr << "perception eval: error: the physics diverged at t = "
              << out["sim_time_s"].get<double>() << " s\n";
    return 3;
  }
  return 0;
}

int cmdPerception(const std::vector<std::string>& argv) {
  if (argv.empty() || argv.front() != "eval") {
    throw InputError(
        "perception: the subcommand is eval: ebba perception eval --robot R --track T"
        " [--perception-pose truth|odometry] [--json]");
  }
  return cmdPerceptionEval({++argv.begin(), argv.end()});
}

}  // namespace

EBBA_COMMAND(
    "perception", "sensed state context against ground truth along a track's path, and its cost",
    "ebba perception eval --robot R --track T [--perception-pose truth|odometry]\n"
    "          [--behavior default|FILE.yaml] [--seed N=0] [--max-time S=600]\n"
    "          [--max-velocity VX (the robot's)] [--json] [--report out.json]\n"
    "          [--map-max-age S=60 (0: never forget)]\n"
    "  The robot follows the track's path with the behavior (default: the robot's\n"
    "  defaults; the follower sets its step lengths and turn rate) and builds its\n"
    "  multi-level surface map from its range sensors (robot.yaml sensors.range) and its\n"
    "  stance feet, placed with the true pose or its contact odometry with the IMU. Every\n"
    "  0.1 s the context beneath it (thesis 3.5) from the map is compared with the one\n"
    "  from the simulator's terrain: the mean absolute error of each feature, the share\n"
    "  of samples the map could answer, the map's CPU cost and the odometry's drift.",
    cmdPerception);

}  // namespace ebba::app
