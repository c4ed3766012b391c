// `ebba experiment fixed-vs-adaptive`: the thesis' central comparison (chapter 7) in one
// command: fixed behaviors (default, presets, the library's best cases) against the case-based
// and the model-based configurator on one track over N seeds, scored as in 5.3.1, into
// DIR/summary.json, summary.md and summary.png. parse -> compute (FixedVsAdaptive) -> render.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/cmd_experiment_chart.h"
#include "app/cli/physics_args.h"
#include "app/station/experiment.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;

const char* kUsage =
    "ebba experiment fixed-vs-adaptive --robot R --track T --library FILE --out DIR\n"
    "                [--seeds N=3] [--jobs N=1] [--max-time S=600] [--max-velocity VX=0.1]\n"
    "                [--quiet] [--perception sensed|ground-truth]\n"
    "                [--perception-pose truth|odometry]\n"
    "  Runs, each at seeds 1..N and following the track's path until its end or --max-time:\n"
    "    default  the robot's default behavior\n"
    "    preset   every shipped behavior preset of the robot (resources/behaviors/R_*.yaml)\n"
    "    library  the 3 best of the library's 10 most evaluated cases (screened at seed 1)\n"
    "    cbr      the case-based configurator over the library (as ebba run --mode cbr)\n"
    "    model    the model-based configurator over the library (as ebba run --mode model)\n"
    "  scored as ebba run scores (thesis 5.3.1). Writes DIR/summary.json, DIR/summary.md and\n"
    "  DIR/summary.png; progress on stderr. --jobs runs that many worker processes; the results\n"
    "  do not depend on it. Exit 4 if a run failed (diverged, a killed worker), 130 on Ctrl-C\n"
    "  (no summary is written).";

struct ExperimentRequest {
  ExperimentOptions options;
  std::string out;
};

ExperimentRequest parse(const std::vector<std::string>& argv) {
  if (argv.empty() || argv.front() != "fixed-vs-adaptive") {
    throw InputError("experiment: unknown experiment '" + (argv.empty() ? "" : argv.front()) +
                     "' (there is: fixed-vs-adaptive)");
  }
  Args args({argv.begin() + 1, argv.end()}, "experiment fixed-vs-adaptive");
  ExperimentRequest r;
  ExperimentOptions& o = r.options;
  o.robot = args.required("robot");
  o.track = args.required("track");
  o.library = args.required("library");
  r.out = args.required("out");
  o.seeds = static_cast<int>(args.integer("seeds", 3, 1, 100));
  o.jobs = static_cast<int>(args.integer("jobs", 1, 1, 256));
  o.max_time_s = args.num("max-time", 600.0, 0.001, 86400.0);
  o.max_velocity = args.num("max-velocity", 0.1, 0.001, 2.0);
  o.progress = !args.flag("quiet");
  perceptionArgs(args, "experiment", o.evaluation);
  args.finish();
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

int cmdExperiment(const std::vector<std::string>& argv) {
  const ExperimentRequest r = parse(argv);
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
    if (!renderExperimentChart(summary, tmp[2], &err)) throw InputError(tmp[2], 0, err);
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

EBBA_COMMAND("experiment",
             "fixed-vs-adaptive: fixed behaviors against the configurators, over seeds", kUsage,
             cmdExperiment);

}  // namespace ebba::app
