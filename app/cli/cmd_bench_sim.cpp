// ebba bench sim: CPU microseconds per physics step of the full simulation step (servos,
// collision, integration, contact feedback, sensors) against a bare ODE loop over the same
// world (motor update, collision, integration only), for each robot on flat and outdoor. The
// robot stands (the physics of holding a pose). The sides run interleaved, --reps times each;
// the ratio is taken per repetition and reported as median [min, max].
#include <cstdio>
#include <iostream>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "core/input_error.h"
#include "sim/simulation.h"

namespace ebba::app {
namespace {

int benchSim(const std::vector<std::string>& argv) {
  Args args(argv, "bench sim");
  const double seconds = args.num("seconds", 5.0, 0.01, 3600.0);
  const long long reps = args.integer("reps", 5, 1, 1000);
  const PhysicsChoice choice = physicsArgs(args, "bench sim");
  const bool json = args.flag("json");
  args.finish();
  nlohmann::json rows = nlohmann::json::array();
  const std::vector<std::string> robots = {"hexapod", "quadruped"};
  std::vector<sim::PhysicsParams> physicsOf;
  for (const std::string& robot : robots)
    physicsOf.push_back(choice.forRobot(*loadScenario(robot, "flat").robot, "bench sim"));
  if (!json) {
    for (size_t k = 0; k < robots.size(); ++k)
      std::printf("physics of %s: %s\n", robots[k].c_str(), physicsSummary(physicsOf[k]).c_str());
    std::printf("CPU time, %lld interleaved repetitions, median [min, max]\n", reps);
    std::printf("%-10s %-8s %24s %24s %22s %14s\n", "robot", "track", "full_us", "bare_us", "ratio",
                "sim_s/cpu_s");
  }
  for (size_t k = 0; k < robots.size(); ++k) {
    const std::string& robot = robots[k];
    const sim::PhysicsParams& physics = physicsOf[k];
    for (const std::string track : {"flat", "outdoor"}) {
      const Scenario sc = loadScenario(robot, track);
      const AbResult r = interleaved(
          static_cast<int>(reps), [&] { return standingUsPerStep(sc, physics, seconds); },
          [&] { return standingUsPerStep(sc, physics, seconds, true); });
      const Spread full = r.aSpread(), bare = r.bSpread(), ratio = r.ratioSpread();
      const double rtf = physics.step_s * 1e6 / full.median;
      rows.push_back({{"robot", robot},
                      {"track", track},
                      {"physics", physicsJson(physics)},
                      {"step_s", physics.step_s},
                      {"iterations", physics.iterations},
                      {"stepper", stepperName(physics.stepper)},
                      {"full_us_per_step", spreadJson(full)},
                      {"bare_us_per_step", spreadJson(bare)},
                      {"ratio", spreadJson(ratio)},
                      {"sim_s_per_cpu_s", rtf}});
      if (!json) {
        std::printf("%-10s %-8s %24s %24s %22s %14.1f\n", robot.c_str(), track.c_str(),
                    spreadText(full, 2).c_str(), spreadText(bare, 2).c_str(),
                    spreadText(ratio, 3).c_str(), rtf);
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("sim",
           "CPU us per physics step vs a bare ODE loop, both robots standing on flat and outdoor, "
           "interleaved [--seconds S=5] [--reps N=5] [PHYSICS: each robot's own by default] "
           "[--json]",
           benchSim);

}  // namespace ebba::app
