// `ebba experiment`: the thesis' experiments, one command each. `list` names them, `run NAME`
// runs one through the resumable harness into DIR/NAME.json, .csv, .md and .png
// (app/station/experiments.h). `fixed-vs-adaptive` is the comparison of chapter 7 as it was
// first written: fixed behaviors (default, presets, the library's best cases) against the
// case-based and the model-based configurator on one track over N seeds, scored as in 5.3.1,
// into DIR/summary.json, summary.md and summary.png. parse -> compute -> render.
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/cmd_experiment_chart.h"
#include "app/cli/physics_args.h"
#include "app/station/experiment.h"
#include "app/station/experiments.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "ebba experiment list\n"
    "  Every experiment, one line each.\n"
    "ebba experiment run NAME --out DIR [--scale quick|full] [--seeds N] [--jobs N=1]\n"
    "                [--library LIB] [--robot R] [--track T] [--max-time S] [--quiet]\n"
    "                [--data FILE.csv:N,...]\n"
    "  Runs one (progress and the time left on stderr) into DIR/NAME.json (every run with its\n"
    "  inputs and results), DIR/NAME.csv, DIR/NAME.md (the summary beside the thesis' figures\n"
    "  and whether its finding holds) and DIR/NAME.png. Each finished run is kept in\n"
    "  DIR/NAME.runs/ at once: run again after an interrupt (exit 130), it does only the runs\n"
    "  that are missing. quick: at most 15 minutes on 2 cores; full: the thesis' size; --seeds\n"
    "  replaces the scale's repetitions, --robot, --track and --max-time (simulated seconds\n"
    "  per run) the experiment's. Exit 4 if a run failed (listed in the report).\n"
    "  regression takes numeric CSV data sets (--data FILE.csv:N, N input columns) and/or\n"
    "  knowledge bases (--library A.ebba,B.ebba); --seeds is its number of folds (5).\n"
    "ebba experiment fixed-vs-adaptive --robot R --track T --library FILE --out DIR\n"
    "                [--seeds N=3] [--jobs N=1] [--max-time S=600] [--max-velocity VX]\n"
    "                [--prio PRESET|FILE] [--k 3] [--merge same-gait|all] [--follow-hold C]\n"
    "                [--context-exponent G] [--velocity-source experience|eq39|hybrid]\n"
    "                [--optimizer cmaes|pso] [--no-uncertainty] [--budget-s S=1]\n"
    "                [--obstacle-clearance M=0.05 | --no-obstacle-clearance]\n"
    "                [--model-posterior targets|sparse] [--model-step-lengths searched|command]\n"
    "                [--quiet] [--perception sensed|ground-truth]\n"
    "                [--perception-pose truth|odometry] [--edr-inhibition axes|corner]\n"
    "                [--lift-guard S=0] [--lift-guard-margin M=0.02]\n"
    "                [--attitude-gain K=0] [--gravity-com-rate R=1] [--controller FILE]\n"
    "                (those six: ebba walk --help)\n"
    "                [PHYSICS: --physics robot|rigid, --step ... as ebba sim --help]\n"
    "  Runs, each at seeds 1..N and following the track's path until its end or --max-time:\n"
    "    default  the robot's default behavior\n"
    "    preset   every shipped behavior preset of the robot (resources/behaviors/R_*.yaml)\n"
    "    library  the 3 best of the library's 10 most evaluated cases (screened at seed 1)\n"
    "    cbr      the case-based configurator over the library (as ebba run --mode cbr)\n"
    "    model    the model-based configurator over the library (as ebba run --mode model)\n"
    "  --prio, --k, --merge, --context-exponent, --velocity-source and the model-based\n"
    "  search's options are the configurators' (as ebba run's; --budget-s 0 makes the\n"
    "  model-based runs independent of the machine's load); --follow-hold and\n"
    "  --max-velocity are every run's (default: the robot's, robot.yaml follower: hold_cycles,\n"
    "  max_velocity_x).\n"
    "  scored as ebba run scores (thesis 5.3.1). Writes DIR/summary.json, DIR/summary.md and\n"
    "  DIR/summary.png; progress on stderr. --jobs runs that many worker processes; the results\n"
    "  do not depend on it. Exit 4 if a run failed (diverged, a killed worker), 130 on Ctrl-C\n"
    "  (no summary is written).";

struct FixedVsAdaptiveRequest {
  ExperimentOptions options;
  std::string out;
};

FixedVsAdaptiveRequest parse(const std::vector<std::string>& argv) {
  Args args({argv.begin() + 1, argv.end()}, "experiment fixed-vs-adaptive");
  FixedVsAdaptiveRequest r;
  ExperimentOptions& o = r.options;
  o.robot = args.required("robot");
  o.track = args.required("track");
  o.library = args.required("library");
  r.out = args.required("out");
  o.seeds = static_cast<int>(args.integer("seeds", 3, 1, 100));
  o.jobs = static_cast<int>(args.integer("jobs", 1, 1, 256));
  o.max_time_s = args.num("max-time", 600.0, 0.001, 86400.0);
  o.max_velocity = maxVelocityArg(args);
  o.progress = !args.flag("quiet");
  o.prioritization =
      adaptation::Prioritization::presetOrFile(args.str("prio", o.prioritization.name));
  configuratorArgs(args, "experiment fixed-vs-adaptive", o.configurator);
  if (args.has("follow-hold")) o.follow_hold_cycles = args.num("follow-hold", 0.5, 0.0, 10.0);
  perceptionArgs(args, "experiment", o.evaluation);
  controllerArgs(args, "experiment fixed-vs-adaptive", o.control);
  const PhysicsChoice physics = physicsArgs(args, "experiment fixed-vs-adaptive");
  args.finish();
  o.physics = physics.forRobot(loadRobotDescription(resolveRobotDir(o.robot)),
                               "experiment fixed-vs-adaptive");
  if (!args.positional().empty()) {
    throw InputError("experiment fixed-vs-adaptive: unexpected argument '" +
                     args.positional().front() + "'");
  }
  return r;
}

// The output folder exists (made if needed) and takes a file; InputError naming --out if not.
void checkOut(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError(dir, 0, "--out: cannot create the folder" + (ec ? ": " + ec.message() : ""));
  }
  const std::string probe = (fs::path(dir) / ".summary.probe").string();
  std::ofstream f(probe);
  f << "x";
  f.close();
  const bool ok = static_cast<bool>(f);
  fs::remove(probe, ec);
  if (!ok) throw InputError(dir, 0, "--out: the folder is not writable");
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw InputError(path, 0, std::string("cannot write: ") + std::strerror(errno));
  f << text;
  f.close();
  if (!f) throw InputError(path, 0, "the file could not be written in full");
}

// Everything under temporary names first, then renamed, the JSON last: an interrupt or a
// failure never leaves a half-written report, and once NAME.json is there the others are too.
void writeReport(const fs::path& dir, const std::string& name, const ExperimentReport& rep) {
  const std::vector<std::string> ext{".png", ".md", ".csv", ".json"};
  std::vector<std::string> tmp, fin;
  for (const auto& e : ext) {
    tmp.push_back((dir / ("." + name + e + ".tmp")).string());
    fin.push_back((dir / (name + e)).string());
  }
  try {
    std::string err;
    std::vector<const ExperimentChart*> panels{&rep.chart};
    for (const ExperimentChart& c : rep.more_panels) panels.push_back(&c);
    if (!renderChart(panels, tmp[0], &err)) throw InputError(tmp[0], 0, err);
    writeText(tmp[1], rep.markdown);
    writeText(tmp[2], reportCsv(rep));
    writeText(tmp[3], rep.json.dump(2) + "\n");
    for (size_t i = 0; i < ext.size(); ++i) fs::rename(tmp[i], fin[i]);
  } catch (...) {
    std::error_code ec;
    for (const auto& t : tmp) fs::remove(t, ec);
    throw;
  }
}

int cmdList() {
  for (const Experiment* e : experiments()) {
    std::printf("%-18s %s\n", e->name(), e->summary());
  }
  return 0;
}

int cmdRun(const std::vector<std::string>& argv) {
  if (argv.size() < 2 || argv[1].rfind("--", 0) == 0) {
    throw InputError("experiment run: name the experiment (ebba experiment list)");
  }
  const Experiment& e = findExperiment(argv[1]);
  Args args({argv.begin() + 2, argv.end()}, std::string("experiment run ") + e.name());
  ExperimentRequest r;
  r.name = e.name();
  r.out = args.required("out");
  const std::string scale = args.str("scale", "quick");
  if (scale != "quick" && scale != "full") {
    throw InputError("experiment run: --scale must be quick or full, got '" + scale + "'");
  }
  r.scale = scale == "quick" ? ExperimentScale::Quick : ExperimentScale::Full;
  r.seeds = static_cast<int>(args.integer("seeds", 0, 0, 100));
  r.jobs = static_cast<int>(args.integer("jobs", 1, 1, 256));
  r.library = args.str("library", "");
  if (args.has("data")) r.data = args.list("data", "");
  r.robot = args.str("robot", "");
  r.track = args.str("track", "");
  r.max_time_s = args.num("max-time", 0.0, 0.0, 86400.0);
  r.progress = !args.flag("quiet");
  args.finish();
  if (!args.positional().empty()) {
    throw InputError("experiment run: unexpected argument '" + args.positional().front() + "'");
  }
  checkOut(r.out);
  HarnessOptions ho;
  ho.name = r.name;
  ho.out_dir = r.out;
  ho.jobs = r.jobs;
  ho.progress = r.progress;
  ExperimentHarness harness(ho);
  const auto t0 = std::chrono::steady_clock::now();
  const ExperimentReport rep = e.run(r, harness);
  if (rep.interrupted) {
    std::fprintf(stderr,
                 "experiment %s: interrupted; the %zu finished runs are kept in %s, run the same "
                 "command to go on\n",
                 r.name.c_str(), harness.ranCount() + harness.resumedCount(),
                 harness.runsDir().c_str());
    return 130;
  }
  writeReport(r.out, r.name, rep);
  std::fputs(rep.markdown.c_str(), stdout);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("wrote %s/%s.{json,csv,md,png}: %zu runs (%zu run now, %zu found done), %.1f s\n",
              r.out.c_str(), r.name.c_str(), harness.ranCount() + harness.resumedCount(),
              harness.ranCount(), harness.resumedCount(), wall);
  std::fflush(stdout);
  return rep.failed > 0 ? 4 : 0;
}

int cmdExperiment(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv.front() == "list") return cmdList();
  if (!argv.empty() && argv.front() == "run") return cmdRun(argv);
  if (argv.empty() || argv.front() != "fixed-vs-adaptive") {
    throw InputError("experiment: unknown subcommand '" + (argv.empty() ? "" : argv.front()) +
                     "' (list, run NAME, fixed-vs-adaptive)");
  }
  const FixedVsAdaptiveRequest r = parse(argv);
  const FixedVsAdaptive exp(r.options);
  checkOut(r.out);
  const ExperimentOutcome outcome = exp.run();
  if (outcome.interrupted) {
    std::fprintf(stderr, "experiment: interrupted; no summary written\n");
    return 130;
  }
  const nlohmann::json summary = exp.summary(outcome);
  const std::string md = exp.markdown(outcome);
  // Everything under temporary names first, then renamed: an interrupt or a failure never
  // leaves a half-written summary (a rename replaces the file whole).
  const fs::path dir(r.out);
  const std::vector<std::string> names{"summary.json", "summary.md", "summary.png"};
  std::vector<std::string> tmp;
  for (const auto& n : names) tmp.push_back((dir / ("." + n + ".tmp")).string());
  try {
    writeText(tmp[0], summary.dump(2) + "\n");
    writeText(tmp[1], md);
    std::string err;
    if (!renderBoxChart(exp.chart(outcome), tmp[2], &err)) throw InputError(tmp[2], 0, err);
    // summary.json last: once it is there, the other two are too.
    for (size_t i = names.size(); i-- > 0;) fs::rename(tmp[i], dir / names[i]);
  } catch (...) {
    std::error_code ec;
    for (const auto& t : tmp) fs::remove(t, ec);
    throw;
  }
  std::fputs(md.c_str(), stdout);
  std::printf("wrote %s, %s, %s (%zu runs, %.1f s)\n", (dir / names[0]).c_str(),
              (dir / names[1]).c_str(), (dir / names[2]).c_str(), outcome.runs.size(),
              outcome.wall_s);
  std::fflush(stdout);
  return outcome.failed > 0 ? 4 : 0;
}

}  // namespace

EBBA_COMMAND("experiment", "the thesis' experiments: list, run NAME (resumable), fixed-vs-adaptive",
             kUsage, cmdExperiment);

}  // namespace ebba::app
