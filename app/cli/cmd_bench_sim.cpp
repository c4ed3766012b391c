// ebba bench sim: microseconds per physics step of the full simulation step (servos, collision,
// integration, contact feedback, sensors) against a bare ODE loop over the same world
// (motor update, collision, quickstep only), for each robot on flat and outdoor.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/cli/cli.h"
#include "app/station/scenario.h"
#include "core/resources.h"
#include "sim/simulation.h"

namespace ebba::app {
namespace {

double usPerStep(sim::Simulation& s, long long steps, bool bare) {
  const auto t0 = std::chrono::steady_clock::now();
  for (long long i = 0; i < steps; ++i) {
    if (bare) {
      s.robot().applyServos();
      s.world().stepBare();
    } else {
      s.step();
    }
  }
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
         static_cast<double>(steps);
}

int benchSim(const std::vector<std::string>& argv) {
  Args args(argv, "bench sim");
  const double seconds = args.num("seconds", 5.0, 0.01, 3600.0);
  const bool json = args.flag("json");
  args.finish();
  const long long steps = static_cast<long long>(seconds / 0.001);
  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf("%-10s %-8s %12s %12s %8s %10s\n", "robot", "track", "full_us", "bare_us", "ratio",
                "rt_factor");
  }
  for (const std::string robot : {"hexapod", "quadruped"}) {
    for (const std::string track : {"flat", "outdoor"}) {
      const Scenario sc = loadScenario(robot, track);
      double full = 0.0, bare = 0.0;
      {
        sim::Simulation s(sc.robot, sc.track);
        s.run(0.5);  // settle on the ground first
        full = usPerStep(s, steps, false);
      }
      {
        sim::Simulation s(sc.robot, sc.track);
        s.run(0.5);
        bare = usPerStep(s, steps, true);
      }
      const double rtf = 1000.0 / full;
      rows.push_back({{"robot", robot},
                      {"track", track},
                      {"full_us_per_step", full},
                      {"bare_us_per_step", bare},
                      {"ratio", full / bare},
                      {"real_time_factor", rtf}});
      if (!json) {
        std::printf("%-10s %-8s %12.2f %12.2f %8.3f %10.1f\n", robot.c_str(), track.c_str(), full,
                    bare, full / bare, rtf);
      }
    }
  }
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("sim",
           "us per physics step vs a bare ODE loop, both robots on flat and outdoor "
           "[--seconds S=5] [--json]",
           benchSim);

}  // namespace ebba::app
