// ebba bench walk: the CPU cost of a full Station step while walking (physics, control every
// 10 ms, self-evaluation) against the bare physics step of the same walk. A first, untimed walk
// records the joint targets the walking controller produced at every physics step; the bare
// side replays them (target update, motor update, collision, integration only), so both sides
// simulate the same motion: the final body states are compared bit for bit and reported. The
// sides run interleaved, --reps times each, for both robots; ratios per repetition, median
// [min, max].
#include <cstdio>
#include <iostream>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/station.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

constexpr double kWarmupS = 2.0;  // walking already when the timing starts

struct Walk {
  Scenario scenario;
  StationOptions options;
  control::VelocityCommand velocity;
  long long steps = 0;
  std::vector<std::vector<double>> targets;  // per timed physics step
  uint64_t station_hash = 0, bare_hash = 0;
};

std::unique_ptr<Station> startWalking(const Walk& w) {
  auto st = std::make_unique<Station>(w.scenario, w.options);
  st->setVelocity(w.velocity);
  st->run(kWarmupS);
  return st;
}

double stationUs(Walk& w) {
  auto st = startWalking(w);
  const double c0 = threadCpuSeconds();
  for (long long i = 0; i < w.steps; ++i) st->step();
  const double us = (threadCpuSeconds() - c0) * 1e6 / static_cast<double>(w.steps);
  w.station_hash = st->simulation().stateHash();
  return us;
}

double bareUs(Walk& w) {
  auto st = startWalking(w);
  sim::Simulation& s = st->simulation();
  const double c0 = threadCpuSeconds();
  for (long long i = 0; i < w.steps; ++i) {
    s.robot().setJointTargets(w.targets[static_cast<size_t>(i)]);
    s.robot().applyServos();
    s.world().stepBare();
    s.robot().carryWarmStart();  // the warm start is physics, not bookkeeping
  }
  const double us = (threadCpuSeconds() - c0) * 1e6 / static_cast<double>(w.steps);
  w.bare_hash = s.stateHash();
  return us;
}

int benchWalk(const std::vector<std::string>& argv) {
  Args args(argv, "bench walk");
  const double seconds = args.num("seconds", 10.0, 0.1, 3600.0);
  const std::string track = args.str("track", "flat");
  const long long reps = args.integer("reps", 5);
  const PhysicsChoice choice = physicsArgs(args, "bench walk");
  const bool json = args.flag("json");
  args.finish();
  if (!(seconds > 0.0) || seconds > 1e4)
    throw InputError("bench walk: --seconds must be in (0, 1e4]");
  if (reps < 1 || reps > 1000) throw InputError("bench walk: --reps must be 1..1000");
  nlohmann::json rows = nlohmann::json::array();
  const std::vector<std::string> robots = {"hexapod", "quadruped"};
  std::vector<sim::PhysicsParams> physicsOf;
  for (const std::string& robot : robots)
    physicsOf.push_back(choice.forRobot(*loadScenario(robot, track).robot, "bench walk"));
  if (!json) {
    for (size_t k = 0; k < robots.size(); ++k)
      std::printf("physics of %s: %s\n", robots[k].c_str(), physicsSummary(physicsOf[k]).c_str());
    std::printf("CPU time, %lld interleaved repetitions, median [min, max]\n", reps);
    std::printf("%-10s %-8s %24s %24s %22s %12s %10s %6s\n", "robot", "track", "station_us",
                "bare_us", "ratio", "rtf_station", "rtf_bare", "same");
  }
  for (size_t k = 0; k < robots.size(); ++k) {
    const std::string& robot = robots[k];
    const sim::PhysicsParams& physics = physicsOf[k];
    Walk w;
    w.scenario = loadScenario(robot, track);
    w.options.sim.physics = physics;
    w.velocity = {robot == "hexapod" ? 0.1 : 0.05, 0.0, 0.0};
    w.steps = std::max(1LL, std::llround(seconds / physics.step_s));
    {
      // The recording walk: the targets in force during each physics step.
      auto st = startWalking(w);
      w.targets.reserve(static_cast<size_t>(w.steps));
      for (long long i = 0; i < w.steps; ++i) {
        st->step();
        w.targets.push_back(st->simulation().robot().jointTargets());
      }
    }
    const AbResult r = interleaved(
        static_cast<int>(reps), [&] { return stationUs(w); }, [&] { return bareUs(w); });
    const bool same = w.station_hash == w.bare_hash;
    const Spread full = r.aSpread(), bare = r.bSpread(), ratio = r.ratioSpread();
    const double stepUs = physics.step_s * 1e6;
    rows.push_back({{"robot", robot},
                    {"track", track},
                    {"physics", physicsJson(physics)},
                    {"step_s", physics.step_s},
                    {"iterations", physics.iterations},
                    {"stepper", stepperName(physics.stepper)},
                    {"station_us_per_step", spreadJson(full)},
                    {"bare_us_per_step", spreadJson(bare)},
                    {"ratio", spreadJson(ratio)},
                    {"real_time_factor_station", stepUs / full.median},
                    {"real_time_factor_bare", stepUs / bare.median},
                    {"same_motion", same}});
    if (!json) {
      std::printf("%-10s %-8s %24s %24s %22s %12.1f %10.1f %6s\n", robot.c_str(), track.c_str(),
                  spreadText(full, 2).c_str(), spreadText(bare, 2).c_str(),
                  spreadText(ratio, 3).c_str(), stepUs / full.median, stepUs / bare.median,
                  same ? "yes" : "NO");
      std::fflush(stdout);
    }
  }
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_BENCH("walk",
           "CPU cost of a full station step vs the bare physics replaying the same joint "
           "targets, both robots walking, interleaved [--seconds S=10] [--track T=flat] "
           "[--reps N=5] [PHYSICS: each robot's own by default] [--json]",
           benchWalk);

}  // namespace ebba::app
