// ebba bench walk: the real-time factor of a full Station step (physics, control every 10 ms,
// self-evaluation) while walking, against the bare physics step of the same world (motor
// update, collision, quickstep), for both robots on flat.
#include <chrono>
#include <cstdio>
#include <iostream>

#include "app/cli/cli.h"
#include "app/station/station.h"

namespace ebba::app {
namespace {

int benchWalk(const std::vector<std::string>& argv) {
  Args args(argv, "bench walk");
  const double seconds = args.num("seconds", 10.0, 0.1, 3600.0);
  const std::string track = args.str("track", "flat");
  const bool json = args.flag("json");
  args.finish();
  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf("%-10s %-8s %14s %14s %8s %10s %10s\n", "robot", "track", "station_us", "bare_us",
                "ratio", "rtf_full", "rtf_bare");
  }
  using Clock = std::chrono::steady_clock;
  for (const std::string robot : {"hexapod", "quadruped"}) {
    const Scenario sc = loadScenario(robot, track);
    const long long steps = static_cast<long long>(seconds / 0.001);
    double full = 0.0, bare = 0.0;
    {
      Station st(sc);
      st.setVelocity({robot == "hexapod" ? 0.1 : 0.05, 0.0, 0.0});
      st.run(2.0);  // walking already
      const auto t0 = Clock::now();
      for (long long i = 0; i < steps; ++i) st.step();
      full = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / steps;
    }
    {
      Station st(sc);
      st.setVelocity({robot == "hexapod" ? 0.1 : 0.05, 0.0, 0.0});
      st.run(2.0);
      auto& s = st.simulation();
      const auto t0 = Clock::now();
      for (long long i = 0; i < steps; ++i) {
        s.robot().applyServos();
        s.world().stepBare();
      }
      bare = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / steps;
    }
    rows.push_back({{"robot", robot},
                    {"track", track},
                    {"station_us_per_step", full},
                    {"bare_us_per_step", bare},
                    {"ratio", full / bare},
                    {"real_time_factor_station", 1000.0 / full},
                    {"real_time_factor_bare", 1000.0 / bare}});
    if (!json) {
      std::printf("%-10s %-8s %14.2f %14.2f %8.3f %10.1f %10.1f\n", robot.c_str(), track.c_str(),
                  full, bare, full / bare, 1000.0 / full, 1000.0 / bare);
    }
  }
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("walk",
           "real-time factor of a full station step vs the bare physics step, both robots "
           "walking [--seconds S=10] [--track T=flat] [--json]",
           benchWalk);

}  // namespace ebba::app
