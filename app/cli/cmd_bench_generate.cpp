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
#include <tuple>

#include <nlohmann/json.hpp>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/generation/knowledge_generation.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"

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

struct GenerateBenchOptions {
  double seconds = 20.0;  // per pair
  long long reps = 5;
  std::vector<std::string> robots;
  // Each side's options over each robot's own physics (the baseline's over the rigid
  // setting, --baseline-physics rigid, unless told otherwise).
  PhysicsChoice physics, baseline;
  bool json = false;
};

GenerateBenchOptions parseGenerateBench(const std::vector<std::string>& argv) {
  Args args(argv, "bench generate");
  GenerateBenchOptions o;
  o.seconds = args.num("seconds", 20.0, 0.1, 3600.0);
  o.reps = args.integer("reps", 5, 1, 100);
  o.robots = args.list("robots", "hexapod,quadruped", {"hexapod", "quadruped"});
  o.physics = physicsArgs(args, "bench generate");
  // The other side: the physics setting to compare with (the one the robots were tuned at).
  o.baseline = physicsArgs(args, "bench generate", "baseline-", true);
  o.json = args.flag("json");
  args.finish();
  return o;
}

// The scenes (flat, a slope, rough ground) and a robot's grid: two cycle times and two speeds
// (the inverse of eq. 3.9 sets the step lengths).
void writeScenes(const std::string& path) {
  std::ofstream f(path);
  f << "length: 8\nscenarios:\n  - {kind: flat}\n  - {kind: slope, angles_deg: [10]}\n"
       "  - {kind: rough, amplitude: 0.03, seeds: [1]}\n";
}

void writeGrid(const std::string& path, const std::string& robot, double seconds) {
  std::ofstream f(path);
  f << "parameters:\n"
    << (robot == "hexapod" ? "  t_cycle: {values: [1.5, 2.5]}\n"
                           : "  t_cycle: {values: [2.5, 4]}\n")
    << "  step_length_z: {range: [0.06, 0.1], values: 2}\n"
    << "velocity: [0.05, 0, 0]\nevaluation_s: " << seconds << "\nwarmup_cycles: 1\n";
}

struct GenerateBenchRow {
  std::string robot;
  sim::PhysicsParams physics, baseline;  // of this robot
  GenerateRun last, last_baseline;       // the last repetition of each side
  Spread per_hour, baseline_per_hour, ratio;
  double sim_per_cpu = 0.0;
};

// The two sides' physics of `robot`.
std::pair<sim::PhysicsParams, sim::PhysicsParams> sidesOf(const GenerateBenchOptions& o,
                                                          const std::string& robot) {
  const RobotDescription d = loadRobotDescription(resolveRobotDir(robot));
  return {o.physics.forRobot(d, "bench generate"),
          o.baseline.forRobot(d, "bench generate", "baseline-")};
}

GenerateBenchRow benchRobot(const GenerateBenchOptions& o, const std::string& robot,
                            const fs::path& dir) {
  const std::string grid = (dir / (robot + "_grid.yaml")).string();
  writeGrid(grid, robot, o.seconds);
  GenerationOptions g;
  g.robot = robot;
  g.grid_file = grid;
  g.scenarios_file = (dir / "scenes.yaml").string();
  g.library = (dir / (robot + ".ebba")).string();
  g.jobs = 1;
  g.progress = false;
  GenerateBenchRow row;
  row.robot = robot;
  std::tie(row.physics, row.baseline) = sidesOf(o, robot);
  g.physics = row.physics;
  GenerationOptions gb = g;
  gb.physics = row.baseline;
  const AbResult r = interleaved(
      static_cast<int>(o.reps),
      [&] {
        row.last = generateOnce(g);
        return row.last.perHour();
      },
      [&] {
        row.last_baseline = generateOnce(gb);
        return row.last_baseline.perHour();
      });
  row.per_hour = r.aSpread();
  row.baseline_per_hour = r.bSpread();
  row.ratio = r.ratioSpread();
  row.sim_per_cpu = row.last.cpu_s > 0.0 ? row.last.pairs * o.seconds / row.last.cpu_s : 0.0;
  return row;
}

nlohmann::json rowJson(const GenerateBenchRow& row) {
  const sim::PhysicsParams &p = row.physics, &b = row.baseline;
  return {{"robot", row.robot},
          {"pairs", row.last.pairs},
          {"pairs_empty", row.last.empty},
          {"experiences", row.last.experiences},
          {"baseline_experiences", row.last_baseline.experiences},
          {"experiences_per_cpu_hour", spreadJson(row.per_hour)},
          {"baseline_experiences_per_cpu_hour", spreadJson(row.baseline_per_hour)},
          {"ratio", spreadJson(row.ratio)},
          {"step_s", p.step_s},
          {"iterations", p.iterations},
          {"stepper", stepperName(p.stepper)},
          {"baseline_step_s", b.step_s},
          {"baseline_iterations", b.iterations},
          {"baseline_stepper", stepperName(b.stepper)},
          {"servo_damping", p.servo_damping},
          {"warm_start", p.warm_start},
          {"baseline_servo_damping", b.servo_damping},
          {"baseline_warm_start", b.warm_start},
          {"sweep_order", sweepOrderName(p.sweep_order)},
          {"baseline_sweep_order", sweepOrderName(b.sweep_order)},
          {"sim_s_per_cpu_s", row.sim_per_cpu}};
}

void printGenerateHeader(const GenerateBenchOptions& o) {
  for (const std::string& robot : o.robots) {
    const auto [p, b] = sidesOf(o, robot);
    std::printf("physics of %s: %s against %s\n", robot.c_str(), physicsSummary(p).c_str(),
                physicsSummary(b).c_str());
  }
  std::printf(
      "CPU time of the parent and its workers, %lld interleaved repetitions, median [min, max]\n",
      o.reps);
  std::printf("%-10s %6s %12s %26s %26s %22s %10s\n", "robot", "pairs", "experiences",
              "exp/cpu-hour", "baseline exp/cpu-hour", "ratio", "sim_x_cpu");
}

void printGenerateRow(const GenerateBenchRow& row) {
  std::printf("%-10s %6zu %5lld/%-6lld %26s %26s %22s %10.1f\n", row.robot.c_str(), row.last.pairs,
              row.last.experiences, row.last_baseline.experiences,
              spreadText(row.per_hour, 0).c_str(), spreadText(row.baseline_per_hour, 0).c_str(),
              spreadText(row.ratio, 3).c_str(), row.sim_per_cpu);
  std::fflush(stdout);
}

int benchGenerate(const std::vector<std::string>& argv) {
  const GenerateBenchOptions o = parseGenerateBench(argv);
  const fs::path dir =
      fs::temp_directory_path() / ("ebba_bench_generate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  writeScenes((dir / "scenes.yaml").string());
  if (!o.json) printGenerateHeader(o);
  nlohmann::json rows = nlohmann::json::array();
  for (const std::string& robot : o.robots) {
    const GenerateBenchRow row = benchRobot(o, robot, dir);
    rows.push_back(rowJson(row));
    if (!o.json) printGenerateRow(row);
  }
  fs::remove_all(dir);
  if (o.json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("generate",
           "experiences per CPU-hour of kb generate at each robot's physics against a baseline "
           "setting, interleaved, both robots (4 behaviors x 3 scenes, 1 job) [--seconds S=20 "
           "per pair] [--reps N=5] [--robots hexapod,quadruped] [PHYSICS: the robot's own by "
           "default] [--baseline-physics robot|rigid=rigid] [--baseline-step S] "
           "[--baseline-iterations N] [--baseline-stepper quickstep|exact] "
           "[--baseline-servo-damping D] [--baseline-sor W] [--baseline-warm-start on|off] "
           "[--baseline-sweep-order creation|trunk] [--json]",
           benchGenerate);

}  // namespace ebba::app
