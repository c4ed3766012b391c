// ebba scan: the robot's range sensors (robot.yaml sensors.range) headless. The robot stands on
// a track at its start, the physics runs to --time, and the scans are written as CSV points;
// `ebba bench scan` measures their CPU cost against the physics step.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "app/cli/bench_stats.h"
#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/scenario.h"
#include "core/input_error.h"
#include "sim/range_sensor.h"
#include "sim/simulation.h"

namespace ebba::app {
namespace {

int cmdScan(const std::vector<std::string>& argv) {
  Args args(argv, "scan");
  const std::string robot = args.required("robot");
  const std::string track = args.required("track");
  const double time = args.num("time", 1.0, 0.0, 86400.0);
  const double window = args.num("for", 0.0, 0.0, 3600.0);
  const std::string only = args.str("sensor", "");
  const std::string out = args.required("out");
  const long long seed = args.integer("seed", 0, 0, (1LL << 53));
  const sim::PhysicsParams physics = physicsArgs(args, "scan");
  args.finish();

  const Scenario sc = loadScenario(robot, track);
  if (sc.robot->range_sensors.empty()) {
    throw InputError(sc.robot->yaml_file, 0, "the robot has no range sensors (sensors.range)");
  }
  sim::SimulationOptions opt;
  opt.seed = static_cast<uint64_t>(seed);
  opt.physics = physics;
  sim::Simulation simulation(sc.robot, sc.track, opt);
  sim::RangeSensors sensors(simulation, opt.seed);
  int chosen = -1;
  if (!only.empty()) {
    chosen = sensors.find(only);
    if (chosen < 0) {
      std::string names;
      for (size_t i = 0; i < sensors.size(); ++i) {
        names += (i ? ", " : "") + sensors.sensor(i).spec().name;
      }
      throw InputError("option --sensor: no range sensor '" + only + "' on " + sc.robot->name +
                       " (" + names + ")");
    }
  }
  if (!simulation.run(time)) {
    std::cerr << "scan: error: the physics diverged at t = " << simulation.time() << " s\n";
    return 3;
  }
  // The first poll scans every sensor now and starts their schedules from here.
  std::vector<sim::RangeScan> scans;
  for (sim::RangeScan& s : sensors.poll()) {
    if (chosen < 0 || s.sensor == chosen) scans.push_back(std::move(s));
  }
  if (window > 0.0) {  // then every scan due at the sensors' rates over the window
    const double end = simulation.time() + window;
    while (simulation.time() + 0.5 * physics.step_s < end) {
      if (!simulation.step()) {
        std::cerr << "scan: error: the physics diverged at t = " << simulation.time() << " s\n";
        return 3;
      }
      for (sim::RangeScan& s : sensors.poll()) {
        if (chosen < 0 || s.sensor == chosen) scans.push_back(std::move(s));
      }
    }
  }

  std::ostringstream csv;
  csv.precision(9);
  csv << "x,y,z,sensor,hit,range_m,time_s\n";
  nlohmann::json summary = nlohmann::json::array();
  for (const sim::RangeScan& s : scans) {
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Eigen::Vector3d& p = s.points[i];
      csv << p.x() << ',' << p.y() << ',' << p.z() << ',' << s.name << ',' << int(s.hit[i]) << ','
          << s.range[i] << ',' << s.time_s << '\n';
    }
  }
  writeReportFile(out, csv.str());
  for (size_t i = 0; i < sensors.size(); ++i) {
    if (chosen >= 0 && static_cast<size_t>(chosen) != i) continue;
    size_t n = 0, rays = 0, hits = 0;
    for (const sim::RangeScan& s : scans) {
      if (s.sensor != static_cast<int>(i)) continue;
      ++n;
      rays += s.points.size();
      hits += s.hits();
    }
    summary.push_back(
        {{"sensor", sensors.sensor(i).spec().name}, {"scans", n}, {"rays", rays}, {"hits", hits}});
  }
  const nlohmann::json report = {{"robot", sc.robot->name},
                                 {"track", sc.track->name},
                                 {"seed", seed},
                                 {"time_s", time},
                                 {"for_s", window},
                                 {"out", out},
                                 {"sensors", summary},
                                 {"base", poseJson(simulation.robot().groundTruth())},
                                 {"state_hash", simulation.stateHash()}};
  std::cout << report.dump(2) << std::endl;
  return 0;
}

// CPU time of the scans at their default rates against the physics steps they ride on, measured
// in the same loop: the share the sensors add to a simulated second.
int benchScan(const std::vector<std::string>& argv) {
  Args args(argv, "bench scan");
  const double seconds = args.num("seconds", 4.0, 0.1, 3600.0);
  const long long reps = args.integer("reps", 3, 1, 1000);
  const std::string track = args.str("track", "outdoor");
  const sim::PhysicsParams physics = physicsArgs(args, "bench scan");
  const bool json = args.flag("json");
  args.finish();
  nlohmann::json rows = nlohmann::json::array();
  if (!json) {
    std::printf(
        "track %s, %g s simulated per repetition, %lld repetitions, CPU time, median "
        "[min, max]\n",
        track.c_str(), seconds, reps);
    std::printf("%-10s %-12s %6s %8s %24s %20s %22s\n", "robot", "sensor", "rays", "rate_hz",
                "us_per_scan", "step_us", "share_of_sim_%");
  }
  for (const std::string robot : {"hexapod", "quadruped"}) {
    const Scenario sc = loadScenario(robot, track);
    for (size_t k = 0; k < sc.robot->range_sensors.size(); ++k) {
      // The robot with this one sensor, so that the time measured is its own.
      auto one = std::make_shared<RobotDescription>(*sc.robot);
      one->range_sensors = {sc.robot->range_sensors[k]};
      std::vector<double> per_scan, per_step, share;
      for (long long r = 0; r < reps; ++r) {
        sim::SimulationOptions opt;
        opt.physics = physics;
        sim::Simulation s(one, sc.track, opt);
        sim::RangeSensors sensors(s, 0);
        s.run(0.5);  // settle first
        const long long steps = std::max(1LL, std::llround(seconds / physics.step_s));
        double step_cpu = 0.0, scan_cpu = 0.0;
        long long scans = 0;
        for (long long i = 0; i < steps; ++i) {
          const double c0 = threadCpuSeconds();
          s.step();
          const double c1 = threadCpuSeconds();
          scans += static_cast<long long>(sensors.poll().size());
          scan_cpu += threadCpuSeconds() - c1;
          step_cpu += c1 - c0;
        }
        per_scan.push_back(scans > 0 ? scan_cpu * 1e6 / static_cast<double>(scans) : 0.0);
        per_step.push_back(step_cpu * 1e6 / static_cast<double>(steps));
        share.push_back(100.0 * scan_cpu / step_cpu);
      }
      const RangeSensorSpec& spec = sc.robot->range_sensors[k];
      const Spread a = spreadOf(per_scan), b = spreadOf(per_step), c = spreadOf(share);
      rows.push_back({{"robot", robot},
                      {"track", track},
                      {"sensor", spec.name},
                      {"rays", spec.rayCount()},
                      {"rate_hz", spec.rate_hz},
                      {"us_per_scan", spreadJson(a)},
                      {"step_us", spreadJson(b)},
                      {"share_of_sim_percent", spreadJson(c)}});
      if (!json) {
        std::printf("%-10s %-12s %6d %8g %24s %20s %22s\n", robot.c_str(), spec.name.c_str(),
                    spec.rayCount(), spec.rate_hz, spreadText(a, 1).c_str(),
                    spreadText(b, 2).c_str(), spreadText(c, 2).c_str());
        std::fflush(stdout);
      }
    }
  }
  if (json) std::cout << rows.dump(2) << std::endl;
  return 0;
}

}  // namespace

EBBA_COMMAND(
    "scan", "the robot's range sensors standing on a track; writes the points as CSV",
    "ebba scan --robot R --track T --out FILE.csv [--time S=1] [--for D=0] [--sensor NAME]\n"
    "          [--seed N=0] " +
        physicsUsage() +
        "\n"
        "  The robot stands at the track's start; the physics runs to S s, then every range\n"
        "  sensor of robot.yaml (sensors.range), or only NAME, scans once; with --for D the\n"
        "  physics runs D s more and every scan due at the sensors' rates is added (a tilting\n"
        "  laser's sweep). CSV columns: x,y,z,sensor,hit,range_m,time_s (world frame; a ray\n"
        "  without return ends at the sensor's max range with hit 0). Prints a JSON summary.",
    cmdScan);

EBBA_BENCH("scan",
           "CPU us per range-sensor scan at the default rates and its share of the physics "
           "time, both robots [--seconds S=4] [--reps N=3] [--track T=outdoor] [--step S] "
           "[--iterations N] [--json]",
           benchScan);

}  // namespace ebba::app
