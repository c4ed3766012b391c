// ebba bench generate: experiences per CPU-hour of `ebba kb generate` (thesis 4.4.2: the
// automated evaluation's throughput) for each robot: a small grid over flat, a slope and rough
// ground, 1 worker, CPU time of the parent and its workers from getrusage. Two physics settings
// (the one in use and a baseline, by default the 1 ms / 40 iterations the robots were tuned at)
// run interleaved, --reps times each; the ratio is taken per repetition.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/generation/knowledge_generation.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

namespace fs = std::filesystem;

double cpuSeconds() {
  double s = 0.0;
  for (int who : {RUSAGE_SELF, RUSAGE_CHILDREN}) {
    rusage u{};
    ::getrusage(who, &u);
    s += u.ru_utime.tv_sec + u.ru_utime.tv_usec * 1e-6 + u.ru_stime.tv_sec +
         u.ru_stime.tv_usec * 1e-6;
  }
  return s;
}

void removeLibrary(const std::string& lib) {
  for (const char* suffix : {"", "-wal", "-shm", ".generate-done", ".generate-lock"}) {
    fs::remove(lib + suffix);
  }
}

struct GenerateRun {
  long long experiences = 0;
  size_t pairs = 0, empty = 0;
  double cpu_s = 0.0, wall_s = 0.0;
  double perHour() const { return cpu_s > 0.0 ? experiences / cpu_s * 3600.0 : 0.0; }
};

GenerateRun generateOnce(GenerationOptions o) {
  removeLibrary(o.library);
  KnowledgeGeneration gen(o);
  const double c0 = cpuSeconds();
  const GenerationSummary s = gen.run();
  if (s.interrupted) {  // a cut-short run is no repetition
    removeLibrary(o.library);
    std::fprintf(stderr, "bench generate: interrupted\n");
    std::exit(130);
  }
  GenerateRun r;
  r.cpu_s = cpuSeconds() - c0;
  r.wall_s = s.wall_s;
  r.experiences = s.experiences;
  r.pairs = s.pairs_done;
  r.empty = s.pairs_empty;
  removeLibrary(o.library);
  return r;
}

int benchGenerate(const std::vector<std::string>& argv) {
  Args args(argv, "bench generate");
  const double seconds = args.num("seconds", 20.0, 0.1, 3600.0);
  const long long reps = args.integer("reps", 5, 1, 100);
  const std::string robotsArg = args.str("robots", "hexapod,quadruped");
  const sim::PhysicsParams physics = physicsArgs(args, "bench generate");
  // The other side: the physics setting to compare with (the one the robots were tuned at).
  sim::PhysicsParams baseline = physics;
  baseline.step_s = args.num("baseline-step", 0.001, 1e-5, 0.01);
  baseline.iterations = static_cast<int>(args.integer("baseline-iterations", 40, 1, 1000));
  baseline.stepper = sim::Stepper::QuickStep;
  const bool json = args.flag("json");
  args.finish();
  std::vector<std::string> robots;
  {
    std::stringstream ss(robotsArg);
    std::string r;
    while (std::getline(ss, r, ',')) {
      if (r != "hexapod" && r != "quadruped")
        throw InputError("bench generate: --robots: unknown robot '" + r + "'");
      robots.push_back(r);
    }
  }
  const fs::path dir =
      fs::temp_directory_path() / ("ebba_bench_generate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string scenes = (dir / "scenes.yaml").string();
  {
    std::ofstream f(scenes);
    f << "length: 8\nscenarios:\n  - {kind: flat}\n  - {kind: slope, angles_deg: [10]}\n"
         "  - {kind: rough, amplitude: 0.03, seeds: [1]}\n";
  }
  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf(
        "physics: step %g s, %d iterations (%s) against step %g s, %d iterations; CPU "
        "time of the parent and its workers, %lld interleaved repetitions, median "
        "[min, max]\n",
        physics.step_s, physics.iterations, stepperName(physics.stepper).c_str(), baseline.step_s,
        baseline.iterations, reps);
    std::printf("%-10s %6s %12s %26s %26s %22s %10s\n", "robot", "pairs", "experiences",
                "exp/cpu-hour", "baseline exp/cpu-hour", "ratio", "sim_x_cpu");
  }
  for (const std::string& robot : robots) {
    const std::string grid = (dir / (robot + "_grid.yaml")).string();
    {
      std::ofstream f(grid);
      // Two cycle times and two speeds (the inverse of eq. 3.9 sets the step lengths).
      f << "parameters:\n"
        << (robot == "hexapod" ? "  t_cycle: {values: [1.5, 2.5]}\n"
                               : "  t_cycle: {values: [2.5, 4]}\n")
        << "  step_length_z: {range: [0.06, 0.1], values: 2}\n"
        << "velocity: [0.05, 0, 0]\nevaluation_s: " << seconds << "\nwarmup_cycles: 1\n";
    }
    GenerationOptions o;
    o.robot = robot;
    o.grid_file = grid;
    o.scenarios_file = scenes;
    o.library = (dir / (robot + ".ebba")).string();
    o.jobs = 1;
    o.progress = false;
    o.physics = physics;
    GenerationOptions ob = o;
    ob.physics = baseline;
    GenerateRun last, lastBase;
    const AbResult r = interleaved(
        static_cast<int>(reps),
        [&] {
          last = generateOnce(o);
          return last.perHour();
        },
        [&] {
          lastBase = generateOnce(ob);
          return lastBase.perHour();
        });
    const Spread a = r.aSpread(), b = r.bSpread(), ratio = r.ratioSpread();
    const double simPerCpu = last.cpu_s > 0.0 ? last.pairs * seconds / last.cpu_s : 0.0;
    rows.push_back({{"robot", robot},
                    {"pairs", last.pairs},
                    {"pairs_empty", last.empty},
                    {"experiences", last.experiences},
                    {"baseline_experiences", lastBase.experiences},
                    {"experiences_per_cpu_hour", spreadJson(a)},
                    {"baseline_experiences_per_cpu_hour", spreadJson(b)},
                    {"ratio", spreadJson(ratio)},
                    {"step_s", physics.step_s},
                    {"iterations", physics.iterations},
                    {"baseline_step_s", baseline.step_s},
                    {"baseline_iterations", baseline.iterations},
                    {"sim_s_per_cpu_s", simPerCpu}});
    if (!json) {
      std::printf("%-10s %6zu %5lld/%-6lld %26s %26s %22s %10.1f\n", robot.c_str(), last.pairs,
                  last.experiences, lastBase.experiences, spreadText(a, 0).c_str(),
                  spreadText(b, 0).c_str(), spreadText(ratio, 3).c_str(), simPerCpu);
      std::fflush(stdout);
    }
  }
  fs::remove_all(dir);
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("generate",
           "experiences per CPU-hour of kb generate at the default physics against a baseline "
           "setting, interleaved, both robots (4 behaviors x 3 scenes, 1 job) [--seconds S=20 "
           "per pair] [--reps N=5] [--robots hexapod,quadruped] [--step S] [--iterations N] "
           "[--baseline-step S=0.001] [--baseline-iterations N=40] [--json]",
           benchGenerate);

}  // namespace ebba::app
