// ebba run: an autonomous traversal (the configurator drives) or a commanded velocity profile,
// scored as in thesis 5.3.1, with a JSON report of the score trace and every applied behavior.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "app/station/autonomous_mode.h"
#include "app/cli/cli.h"
#include "app/station/experience_recorder.h"
#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "core/input_error.h"
#include "core/yaml_reader.h"

namespace ebba::app {
namespace {

struct ProfileStep {
  double at_s;
  control::VelocityCommand v;
};

// A velocity profile (thesis 7.1): steps: [{at_s, velocity: [vx, vy, vrot_deg_s]}], and an
// optional heading correction toward the x axis (eq. 7.1) with correction_m (c_x).
struct Profile {
  std::vector<ProfileStep> steps;
  double correction_m = 10.0;
  bool correct = true;
  double duration_s = 0.0;
};

Profile loadProfile(const std::string& file) {
  const YamlNode y = YamlNode::loadFile(file);
  y.requireKnownKeys({"steps", "correction_m", "heading_correction", "duration_s"});
  Profile p;
  p.correction_m = y.get("correction_m", p.correction_m);
  p.correct = y.get("heading_correction", p.correct);
  const YamlNode s = y["steps"];
  if (!s.isSequence() || s.size() == 0) s.fail("expected a non-empty list of steps");
  for (size_t i = 0; i < s.size(); ++i) {
    const YamlNode e = s.at(i);
    e.requireKnownKeys({"at_s", "velocity"});
    const auto v = e["velocity"].asDoubles(3);
    p.steps.push_back({e["at_s"].asDouble(), {v[0], v[1], v[2] * M_PI / 180.0}});
    if (i > 0 && p.steps[i].at_s <= p.steps[i - 1].at_s) e["at_s"].fail("times must increase");
  }
  p.duration_s = y.get("duration_s", p.steps.back().at_s + 10.0);
  return p;
}

int cmdRun(const std::vector<std::string>& argv) {
  Args args(argv, "run");
  const std::string robot = args.required("robot");
  const std::string track = args.required("track");
  const std::string mode = args.str("mode", "cbr");
  const std::string libraryFile = args.required("library");
  AutonomousOptions ao;
  ao.k = static_cast<int>(args.integer("k", 3));
  ao.learn = args.flag("learn");
  ao.wait_for_evaluation = args.flag("wait-for-evaluation");
  ao.setup = args.str("setup", "sim");
  const std::string prio = args.str("prio", "path_following");
  const std::string profileFile = args.str("profile", "");
  const std::string modelFile = args.str("model", "");
  const long long seed = args.integer("seed", 0);
  const std::string reportFile = args.str("report", "");
  const double maxTime = args.num("max-time", 600.0);
  const double maxVx = args.num("max-velocity", 0.1);
  const std::string operatorName = args.str("operator", "autonomous");
  args.finish();
  if (mode != "cbr" && mode != "model") throw InputError("run: --mode must be cbr or model");
  if (ao.k < 1 || ao.k > 50) throw InputError("run: --k must be 1..50");
  ao.kind = mode == "cbr" ? ConfiguratorKind::CaseBased : ConfiguratorKind::ModelBased;

  const Scenario sc = loadScenario(robot, track);
  StationOptions so;
  so.sim.seed = static_cast<uint64_t>(seed);
  so.follow.max_velocity_x = maxVx;
  Station station(sc, so);
  std::unique_ptr<ExperienceRecorder> recorder;
  if (ao.learn) {
    RecorderOptions ro;
    ro.library = libraryFile;
    ro.operator_name = operatorName;
    ro.setup = ao.setup;
    ro.selection = adaptation::Selection::Auto;
    recorder = std::make_unique<ExperienceRecorder>(sc.robot->name, ro);
  }
  adaptation::BehaviorLibrary library =
      adaptation::BehaviorLibrary::open(libraryFile, sc.robot->name);
  std::unique_ptr<adaptation::PerformanceModel> model;
  if (!modelFile.empty()) {
    model = std::make_unique<adaptation::PerformanceModel>(
        adaptation::PerformanceModel::load(modelFile, sc.robot->name));
  }
  AutonomousMode autonomous(station, library, ao, std::move(model));
  autonomous.setPrioritization(adaptation::Prioritization::presetOrFile(prio));

  nlohmann::json behaviors = nlohmann::json::array();
  long long recorded = 0;
  control::Behavior lastApplied = station.controller().commandedBehavior();
  station.addExperienceListener([&](Station&, const adaptation::Experience& e) {
    if (recorder) {
      recorder->store(e);
      ++recorded;
    }
  });
  RunScorer scorer(station);
  Profile profile;
  const bool useProfile = !profileFile.empty();
  if (useProfile) {
    profile = loadProfile(profileFile);
  } else {
    station.setFollowPath(true);
  }
  const auto t0 = std::chrono::steady_clock::now();
  size_t nextStep = 0;
  // Per profile step: the commanded and the achieved (ground truth) forward velocity.
  nlohmann::json profileReport = nlohmann::json::array();
  double stepStartT = station.time(), stepStartX = station.status().base.position.x();
  auto closeStep = [&](size_t i) {
    const double dt = station.time() - stepStartT;
    if (i == 0 || dt <= 0.0) return;
    profileReport.push_back(
        {{"at_s", profile.steps[i - 1].at_s},
         {"commanded_vx", profile.steps[i - 1].v.vx},
         {"actual_vx", (station.status().base.position.x() - stepStartX) / dt}});
    stepStartT = station.time();
    stepStartX = station.status().base.position.x();
  };
  const double endTime = useProfile ? std::min(maxTime, profile.duration_s) : maxTime;
  while (station.time() < endTime) {
    if (useProfile) {
      // Velocity steps over time; eq. 7.1 corrects the heading toward the x axis.
      while (nextStep < profile.steps.size() && station.time() >= profile.steps[nextStep].at_s) {
        closeStep(nextStep);
        ++nextStep;
      }
      if (nextStep > 0) {
        control::VelocityCommand v = profile.steps[nextStep - 1].v;
        if (profile.correct) {
          const auto& b = station.status().base;
          const double tCmd = nextStep < profile.steps.size()
                                  ? profile.steps[nextStep].at_s - profile.steps[nextStep - 1].at_s
                                  : 10.0;
          v.vrot = -(std::atan2(b.position.y(), profile.correction_m) + b.rpy().z()) / tCmd;
          v.vrot = std::round(v.vrot / (M_PI / 180.0)) * (M_PI / 180.0);
        }
        const auto& c = station.status().command;
        if (c.vx != v.vx || c.vy != v.vy || c.vrot != v.vrot) station.setVelocity(v);
      }
    }
    for (int i = 0; i < station.controlEvery(); ++i) {
      if (!station.step()) {
        std::cerr << "run: error: the physics diverged at t = " << station.time() << " s\n";
        return 3;
      }
    }
    scorer.sample(station);
    if (station.controller().commandedBehavior() != lastApplied) {
      lastApplied = station.controller().commandedBehavior();
      nlohmann::json b;
      for (int i = 0; i < control::kBehaviorSize; ++i)
        b[control::paramInfo()[i].name] = lastApplied[i];
      behaviors.push_back({{"t_s", station.time()}, {"behavior", b}});
    }
    // Failures (tip-overs, bounds exits) set the robot back to the path inside the Station.
    if (!useProfile && station.status().path_done) break;
  }
  if (useProfile) closeStep(nextStep);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RunScores s = scorer.scores();
  nlohmann::json out = {
      {"robot", sc.robot->name},
      {"track", sc.track->name},
      {"mode", mode},
      {"seed", seed},
      {"scores", s.json()},
      {"traversal_time_s", station.time()},
      {"energy_wh", scorer.energyWh()},
      {"new_context_evaluations", autonomous.newContextEvaluations()},
      {"experiences_recorded", recorded},
      {"inferences", autonomous.inferences()},
      {"real_time_factor", wall > 0 ? station.time() / wall : 0.0},
      {"score_trace", scorer.trace()},
      {"profile", profileReport},
      {"behaviors", behaviors},
  };
  std::printf(
      "run %s on %s (%s): accuracy %.1f %%  efficiency %.1f %%  stability %.1f %%  failures %d  "
      "completed %s  overall %.1f %%  time %.1f s  new context evaluations %lld\n",
      sc.robot->name.c_str(), sc.track->name.c_str(), mode.c_str(), s.accuracy, s.efficiency,
      s.stability, s.failures, s.completed ? "yes" : "no", s.overall, station.time(),
      autonomous.newContextEvaluations());
  if (!reportFile.empty()) {
    std::ofstream f(reportFile);
    if (!f) throw InputError(reportFile, 0, "cannot write the report");
    f << out.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

EBBA_COMMAND(
    "run", "an autonomous traversal or velocity profile driven by a configurator",
    "ebba run --robot R --track T --library FILE [--mode cbr|model] [--model FILE]\n"
    "         [--k 3] [--learn] [--wait-for-evaluation] [--prio PRESET|FILE]\n"
    "         [--profile FILE.yaml] [--seed N] [--report out.json] [--max-time S=600]\n"
    "         [--max-velocity VX=0.1] [--setup sim] [--operator NAME]\n"
    "  PRESET: path_following (Table 5.2), efficiency, stability, vibration, accuracy.\n"
    "  A profile: steps: [{at_s, velocity: [vx, vy, vrot_deg_s]}], correction_m (eq. 7.1).",
    cmdRun);

}  // namespace ebba::app
