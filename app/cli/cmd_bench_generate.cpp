// ebba bench generate: experiences per CPU-hour of `ebba kb generate` (thesis 4.4.2: the
// automated evaluation's throughput) for each robot: a small grid over flat, a slope and rough
// ground, 1 worker, CPU time of the parent and its workers from getrusage.
#include <sys/resource.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/cli/cli.h"
#include "app/generation/knowledge_generation.h"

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

int benchGenerate(const std::vector<std::string>& argv) {
  Args args(argv, "bench generate");
  const double seconds = args.num("seconds", 20.0, 0.1, 3600.0);
  const bool json = args.flag("json");
  args.finish();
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
    std::printf("%-10s %6s %6s %12s %10s %10s %14s %12s\n", "robot", "pairs", "empty",
                "experiences", "cpu_s", "wall_s", "exp/cpu-hour", "sim_x_cpu");
  }
  for (const std::string robot : {"hexapod", "quadruped"}) {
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
    const std::string lib = (dir / (robot + ".ebba")).string();
    removeLibrary(lib);
    GenerationOptions o;
    o.robot = robot;
    o.grid_file = grid;
    o.scenarios_file = scenes;
    o.library = lib;
    o.jobs = 1;
    o.progress = false;
    KnowledgeGeneration gen(o);
    const double c0 = cpuSeconds();
    const GenerationSummary s = gen.run();
    const double cpu = cpuSeconds() - c0;
    const double perHour = cpu > 0.0 ? s.experiences / cpu * 3600.0 : 0.0;
    const double simPerCpu = cpu > 0.0 ? s.pairs_done * seconds / cpu : 0.0;  // upper bound
    rows.push_back({{"robot", robot},
                    {"pairs", s.pairs_done},
                    {"pairs_empty", s.pairs_empty},
                    {"experiences", s.experiences},
                    {"cpu_s", cpu},
                    {"wall_s", s.wall_s},
                    {"experiences_per_cpu_hour", perHour},
                    {"sim_s_per_cpu_s", simPerCpu}});
    if (!json) {
      std::printf("%-10s %6zu %6zu %12lld %10.1f %10.1f %14.0f %12.1f\n", robot.c_str(),
                  s.pairs_done, s.pairs_empty, s.experiences, cpu, s.wall_s, perHour, simPerCpu);
      std::fflush(stdout);
    }
    removeLibrary(lib);
  }
  fs::remove_all(dir);
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("generate",
           "experiences per CPU-hour of kb generate, both robots (4 behaviors x 3 scenes, 1 job) "
           "[--seconds S=20 per pair] [--json]",
           benchGenerate);

}  // namespace ebba::app
