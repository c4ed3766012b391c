// ebba run: an autonomous traversal (the configurator drives) or a commanded velocity profile,
// scored as in thesis 5.3.1, with a JSON report of the score trace and every applied behavior.
// parse -> compute (a Session) -> render.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "adaptation/case_base.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/cli/walk_trace.h"
#include "app/station/configurator_options.h"
#include "app/station/session.h"
#include "app/station/velocity_profile.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

struct RunRequest {
  std::string robot, track, profile, report, trace;
  long long seed = 0;
  double max_time = 600.0;
  double live_s = 0.0;  // > 0: one line of the current scores to stderr every live_s sim seconds
  PhysicsChoice physics;
  SessionOptions session;
};

RunRequest parse(const std::vector<std::string>& argv) {
  Args args(argv, "run");
  RunRequest r;
  r.robot = args.required("robot");
  r.track = args.required("track");
  SessionOptions& so = r.session;
  so.mode = parseMode(args.str("mode", "cbr"));
  so.library = args.required("library");
  so.create_library = false;
  AutonomousOptions& ao = so.autonomous;
  configuratorArgs(args, "run", ao);
  ao.learn = args.flag("learn");
  ao.wait_for_evaluation = args.flag("wait-for-evaluation");
  ao.setup = args.str("setup", "sim");
  so.prioritization = adaptation::Prioritization::presetOrFile(args.str("prio", "path_following"));
  r.profile = args.str("profile", "");
  so.model_file = args.str("model", "");
  r.seed = args.integer("seed", 0, 0, (1LL << 53));
  r.report = args.str("report", "");
  r.trace = args.str("trace", "");
  r.max_time = args.num("max-time", 600.0, 1.0, 86400.0);
  r.live_s = args.num("live", 0.0, 0.0, 86400.0);
  so.recorder.operator_name = args.str("operator", "autonomous");
  perceptionArgs(args, "run", so.station.evaluation);
  controllerArgs(args, "run", so.station.control);
  followArgs(args, so.station);
  r.physics = physicsArgs(args, "run");
  args.finish();
  if (!isAutonomous(so.mode)) throw InputError("run: --mode must be cbr or model");
  so.station.sim.seed = static_cast<uint64_t>(r.seed);
  // With learning, the run's experiences are also stored in the library.
  so.recording = ao.learn;
  so.recorder.setup = ao.setup;
  so.recorder.selection = adaptation::Selection::Auto;
  return r;
}

nlohmann::json behaviorJson(const control::Behavior& b) {
  nlohmann::json j;
  for (int i = 0; i < control::kBehaviorSize; ++i) j[control::paramInfo()[i].name] = b[i];
  return j;
}

// Returns the report, or throws; `diverged` tells the caller to exit 3.
nlohmann::json compute(const RunRequest& r, bool& diverged) {
  const Scenario sc = loadScenario(r.robot, r.track);
  SessionOptions so = r.session;
  so.station.sim.physics = r.physics.forRobot(*sc.robot, "run");
  Session session(sc, so);
  Station& station = session.station();
  const bool useProfile = !r.profile.empty();
  std::unique_ptr<ProfileDriver> profile;
  double endTime = r.max_time;
  if (useProfile) {
    const VelocityProfile p = VelocityProfile::load(r.profile);
    endTime = std::min(endTime, p.duration_s);
    profile = std::make_unique<ProfileDriver>(p, station);
    station.addExperienceListener(
        [&profile](Station&, const adaptation::Experience& e) { profile->experience(e); });
  } else {
    session.apply(command::FollowPath{true});
  }
  nlohmann::json behaviors = nlohmann::json::array();
  control::Behavior logged = station.controller().commandedBehavior();
  auto logBehavior = [&](Session& s) {
    const control::Behavior& b = s.station().controller().commandedBehavior();
    if (b == logged) return;
    logged = b;
    behaviors.push_back({{"t_s", s.station().time()}, {"behavior", behaviorJson(b)}});
  };
  WalkTrace trace(r.trace);
  const auto t0 = std::chrono::steady_clock::now();
  double nextLive = r.live_s;
  const Session::DriveResult res = session.drive(endTime, !useProfile, [&](Session& s) {
    logBehavior(s);
    trace.sample(s.station());
    if (profile) profile->update(s.station());
    if (r.live_s > 0.0 && s.station().time() >= nextLive) {
      nextLive += r.live_s;
      const auto v = s.view();  // the scores as published; the time is the station's own
      std::fprintf(stderr,
                   "t %6.1f s  path %3.0f %%  accuracy %5.1f %%  efficiency %5.1f %%  stability "
                   "%5.1f %%  failures %d  overall %5.1f %%\n",
                   s.station().time(), 100.0 * v->scores.progress, v->scores.accuracy,
                   v->scores.efficiency, v->scores.stability, v->scores.failures,
                   v->scores.overall);
    }
  });
  logBehavior(session);
  trace.sample(station);
  trace.close();
  diverged = res.diverged;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto view = session.view();
  const AutonomousMode& a = *session.autonomous();
  const nlohmann::json configurator = configuratorJson(r.session.autonomous);
  nlohmann::json report = {
      {"robot", view->robot},
      {"track", view->track},
      {"mode", modeName(view->mode)},
      // Named at the top level before `configurator` held them all; kept for the reports' readers.
      {"velocity_source", configurator.at("velocity_source")},
      {"merge", configurator.at("merge")},
      {"obstacle_clearance_m", configurator.at("obstacle_clearance_m")},
      {"search_budget_s", configurator.at("search_budget_s")},
      {"configurator", configurator},
      {"seed", r.seed},
      {"scores", view->scores.json()},
      {"traversal_time_s", station.time()},
      {"energy_wh", session.scorer().energyWh()},
      {"new_context_evaluations", a.newContextEvaluations()},
      {"experiences_recorded", view->recorded},
      {"inferences", a.inferences()},
      {"real_time_factor", wall > 0 ? station.time() / wall : 0.0},
      {"score_trace", session.scorer().trace()},
      {"profile", profile ? profile->report(station) : nlohmann::json::array()},
      {"behaviors", behaviors},
      {"controller", controllerJson(r.session.station.control)},
      {"follow_hold_cycles", station.followHoldCycles()},
      {"max_velocity", station.follower().options().max_velocity_x},
      {"physics", physicsJson(*so.station.sim.physics)},
  };
  // A run that stopped short of the end of the path (--max-time, a profile's end) joins the
  // library's run history as well, as the station's does when it quits.
  const long long errors = session.view()->error_count;
  session.apply(command::NewRun{});
  session.publishView();
  if (session.view()->error_count != errors) report["store_error"] = session.view()->error;
  return report;
}

void render(const nlohmann::json& out, const std::string& reportFile) {
  const nlohmann::json& s = out["scores"];
  std::printf(
      "run %s on %s (%s): accuracy %.1f %%  efficiency %.1f %%  stability %.1f %%  failures %d  "
      "completed %s  overall %.1f %%  time %.1f s  new context evaluations %lld\n",
      out["robot"].get<std::string>().c_str(), out["track"].get<std::string>().c_str(),
      out["mode"].get<std::string>().c_str(), s["accuracy"].get<double>(),
      s["efficiency"].get<double>(), s["stability"].get<double>(), s["failures"].get<int>(),
      s["completed"].get<bool>() ? "yes" : "no", s["overall"].get<double>(),
      out["traversal_time_s"].get<double>(), out["new_context_evaluations"].get<long long>());
  if (!reportFile.empty()) writeReportFile(reportFile, out);
}

int cmdRun(const std::vector<std::string>& argv) {
  const RunRequest r = parse(argv);
  bool diverged = false;
  const nlohmann::json out = compute(r, diverged);
  if (diverged) {
    std::cerr << "run: error: the physics diverged at t = " << out["traversal_time_s"] << " s\n";
    return 3;
  }
  render(out, r.report);
  if (out.contains("store_error")) {
    std::cerr << "run: error: " << out["store_error"].get<std::string>() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

EBBA_COMMAND(
    "run", "an autonomous traversal or velocity profile driven by a configurator",
    "ebba run --robot R --track T --library FILE [--mode cbr|model] [--model FILE]\n"
    "         [--k 3] [--merge same-gait|all] [--context-exponent G] [--learn]\n"
    "         [--wait-for-evaluation]\n"
    "         [--prio PRESET|FILE]\n"
    "         [--profile FILE.yaml] [--seed N] [--report out.json] [--trace out.csv]\n"
    "         [--max-time S=600]\n"
    "         [--max-velocity VX] [--follow-hold C] [--setup sim] [--operator NAME]\n"
    "         [--optimizer cmaes|pso] [--no-uncertainty] [--model-posterior targets|sparse]\n"
    "         [--budget-s S=1]\n"
    "         [--obstacle-clearance M=0.05 | --no-obstacle-clearance]\n"
    "         [--velocity-source experience|eq39|hybrid] [--model-step-lengths searched|command]\n"
    "         [--live S]\n"
    "         [--perception sensed|ground-truth] [--perception-pose truth|odometry]\n"
    "         [--edr-inhibition axes|corner] [--lift-guard S=0] [--lift-guard-margin M=0.02]\n"
    "         [--attitude-gain K=0] [--gravity-com-rate R=1] [--controller FILE]\n"
    "         (those six: ebba walk --help)\n"
    "         [PHYSICS: --physics robot|rigid, --step ... as ebba sim --help]\n"
    "  PRESET: path_following (Table 5.2), efficiency, stability, vibration, accuracy,\n"
    "    scores (w_dsa, w_epd 1.0: the features behind the run's scores; README).\n"
    "  A profile: steps: [{at_s, velocity: [vx, vy, vrot_deg_s]}], correction_m (eq. 7.1).\n"
    "  --model-posterior: the performance model trained from the library (without\n"
    "    --model): SOGPR's sparse posterior on every experience (sparse, the default) or\n"
    "    the thesis' own (targets: Table 6.1's sliding window on averaged targets).\n"
    "  --context-exponent G: case-based, s_c = s_a s_z^G (1: the thesis' eq. 5.2; 20\n"
    "    makes the state context decide between cases, README). Default: the library's\n"
    "    (`ebba kb standard` writes its recipe's; kb stats shows it), else 1.\n"
    "  --merge: case-based, which of the k best cases eq. 5.7 merges: those of the best\n"
    "    case's gait (same-gait, the default: phase_shift within 0.1; README) or all.\n"
    "  --max-velocity VX: the follower's top forward speed, m/s (default: the robot's,\n"
    "    robot.yaml follower: max_velocity_x; the hexapod's 0.15 as the thesis' 5.3.1, else 0.1).\n"
    "  --follow-hold C: each follower command is held C step cycles plus the blend while\n"
    "    nothing is kept (default: the robot's, robot.yaml follower: hold_cycles, 0.5;\n"
    "    with --learn or --wait-for-evaluation: 2, whole evaluated cycles).\n"
    "  --obstacle-clearance M: model-based, where the state context has a step up ahead\n"
    "    the foot lift is searched from its height plus M (m); --no-obstacle-clearance:\n"
    "    the whole range, as the thesis (README).\n"
    "  --budget-s S: model-based, each search's wall-clock limit (thesis 7.1: 1 s); with it\n"
    "    a run depends on the machine's load, 0: only the evaluation limit, the same run at\n"
    "    every load.\n"
    "  --model-step-lengths: model-based, the step lengths and turn rate of the search's\n"
    "    candidates: varied by the search as the thesis (searched, the default; eq. 3.9\n"
    "    replaces them afterwards) or eq. 3.9's for the command at each candidate's cycle, so\n"
    "    that the model predicts the behavior applied (command; needs --velocity-source eq39).\n"
    "  --live S: the current scores on stderr every S seconds of simulated time.\n"
    "  --trace: one CSV row per control period, as ebba walk --trace writes it.",
    cmdRun);

}  // namespace ebba::app
