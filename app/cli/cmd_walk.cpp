// ebba walk: the robot walks a track with a behavior, at a commanded velocity or following the
// track's path; prints what it achieved against eq. 3.9.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>

#include "app/cli/cli.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "app/station/walk_stats.h"
#include "core/input_error.h"

namespace ebba::app {
namespace {

int cmdWalk(const std::vector<std::string>& argv) {
  Args args(argv, "walk");
  const std::string robot = args.required("robot");
  const std::string track = args.required("track");
  const std::string behaviorArg = args.str("behavior", "default");
  const bool follow = args.flag("follow-path");
  const bool hasVelocity = args.has("velocity");
  std::vector<double> vel = hasVelocity ? args.nums("velocity", 3) : std::vector<double>{0, 0, 0};
  const double duration = args.num("duration", 30.0);
  const long long seed = args.integer("seed", 0);
  const std::string reportFile = args.str("report", "");
  const bool noEdr = args.flag("no-edr");
  const double maxVx = args.num("max-velocity", 0.1);
  args.finish();
  if (follow == hasVelocity)
    throw InputError("walk: give exactly one of --velocity and --follow-path");
  if (!(duration > 0.0) || duration > 1e5)
    throw InputError("walk: --duration must be in (0, 1e5] s");

  const Scenario sc = loadScenario(robot, track);
  StationOptions opt;
  opt.sim.seed = static_cast<uint64_t>(seed);
  opt.control.edr = !noEdr;
  opt.follow.max_velocity_x = maxVx;
  opt.reset_on_failure = false;  // report where and how often it fell, without help
  Station station(sc, opt);
  const auto& schema = station.controller().schema();
  control::Behavior behavior = schema.defaults();
  std::vector<control::ClampReport> clamped;
  if (behaviorArg != "default") behavior = schema.loadPreset(behaviorArg, &clamped);
  station.controller().setBehaviorImmediately(behavior);
  station.setBehavior(behavior);
  for (const auto& c : clamped) {
    std::cerr << "walk: " << c.name << " = " << c.requested << " is outside its limits; using "
              << c.applied << "\n";
  }
  if (follow) {
    station.setFollowPath(true);
  } else {
    control::VelocityCommand v{vel[0], vel[1], vel[2] * M_PI / 180.0};
    for (const auto& c : station.setVelocity(v)) {
      std::cerr << "walk: the command needs " << c.name << " = " << c.requested
                << ", outside its limits; using " << c.applied << "\n";
    }
  }
  // The applied behavior once blended: no blend time for the first step.
  WalkStats stats(station, follow);
  const auto t0 = std::chrono::steady_clock::now();
  bool ok = true;
  const long long steps = std::llround(duration / station.simulation().world().params().step_s);
  for (long long i = 0; i < steps && ok; ++i) {
    ok = station.step();
    if (i % station.controlEvery() == 0) stats.sample(station);
    if (follow && station.status().path_done) break;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json out = stats.report(station);
  out["robot"] = sc.robot->name;
  out["track"] = sc.track->name;
  out["seed"] = seed;
  out["mode"] = follow ? "follow-path" : "velocity";
  out["wall_time_s"] = wall;
  out["real_time_factor"] = wall > 0.0 ? station.time() / wall : 0.0;
  out["diverged"] = station.diverged();
  out["edr"] = !noEdr;
  std::cout << out.dump(2) << std::endl;
  if (!reportFile.empty()) {
    std::ofstream f(reportFile);
    if (!f) throw InputError(reportFile, 0, "cannot write the report");
    f << out.dump(2) << "\n";
  }
  if (!ok) {
    std::cerr << "walk: error: the physics diverged at t = " << station.time() << " s\n";
    return 3;
  }
  return 0;
}

}  // namespace

EBBA_COMMAND("walk", "walk a track at a velocity or along its path; prints JSON",
             "ebba walk --robot R --track T [--behavior default|FILE.yaml]\n"
             "          (--velocity vx,vy,vrot | --follow-path [--max-velocity VX=0.1])\n"
             "          [--duration S=30] [--seed N=0] [--report out.json] [--no-edr]\n"
             "  vx, vy in m/s, vrot in deg/s. The step lengths and turn rate for the velocity\n"
             "  come from the inverse of eq. 3.9 at the behavior's t_cycle and t_shift.",
             cmdWalk);

}  // namespace ebba::app
