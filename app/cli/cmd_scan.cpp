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

struct ScanRequest {
  std::string robot, track, only, out;
  double time = 1.0, window = 0.0;
  long long seed = 0;
  PhysicsChoice physics;
};

ScanRequest parseScan(const std::vector<std::string>& argv) {
  Args args(argv, "scan");
  ScanRequest r;
  r.robot = args.required("robot");
  r.track = args.required("track");
  r.time = args.num("time", 1.0, 0.0, 86400.0);
  r.window = args.num("for", 0.0, 0.0, 3600.0);
  r.only = args.str("sensor", "");
  r.out = args.required("out");
  r.seed = args.integer("seed", 0, 0, (1LL << 53));
  r.physics = physicsArgs(args, "scan");
  args.finish();
  return r;
}

// The index of the sensor named `name` (-1 for an empty name: every sensor); an unknown name is
// an error listing the robot's sensors.
int chooseSensor(const sim::RangeSensors& sensors, const std::string& name,
                 const std::string& robot) {
  if (name.empty()) return -1;
  const int chosen = sensors.find(name);
  if (chosen >= 0) return chosen;
  std::string names;
  for (size_t i = 0; i < sensors.size(); ++i) {
    names += (i ? ", " : "") + sensors.sensor(i).spec().name;
  }
  throw InputError("option --sensor: no range sensor '" + name + "' on " + robot + " (" + names +
                   ")");
}

// Runs to the request's time, scans every sensor (or the chosen one) once and then every scan
// due over the window. False if the physics diverged.
bool collectScans(const ScanRequest& r, sim::Simulation& simulation, sim::RangeSensors& sensors,
                  int chosen, std::vector<sim::RangeScan>& scans) {
  if (!simulation.run(r.time)) return false;
  auto take = [&] {
    // The first poll scans every sensor now and starts their schedules from here.
    for (sim::RangeScan& s : sensors.poll()) {
      if (chosen < 0 || s.sensor == chosen) scans.push_back(std::move(s));
    }
  };
  take();
  const double end = simulation.time() + r.window;
  while (r.window > 0.0 && simulation.time() + 0.5 * simulation.world().params().step_s < end) {
    if (!simulation.step()) return false;
    take();
  }
  return true;
}

std::string scanCsv(const std::vector<sim::RangeScan>& scans) {
  std::ostringstream csv;
  csv.precision(9);
  csv << "x,y,z,sensor,hit,range_m,time_s\n";
  for (const sim::RangeScan& s : scans) {
    for (size_t i = 0; i < s.points.size(); ++i) {
      const Eigen::Vector3d& p = s.points[i];
      csv << p.x() << ',' << p.y() << ',' << p.z() << ',' << s.name << ',' << int(s.hit[i]) << ','
          << s.range[i] << ',' << s.time_s << '\n';
    }
  }
  return csv.str();
}

nlohmann::json scanSummary(const ScanRequest& r, const Scenario& sc,
                           const sim::Simulation& simulation, const sim::RangeSensors& sensors,
                           int chosen, const std::vector<sim::RangeScan>& scans) {
  nlohmann::json summary = nlohmann::json::array();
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
  return {{"robot", sc.robot->name},
          {"track", sc.track->name},
          {"seed", r.seed},
          {"time_s", r.time},
          {"for_s", r.window},
          {"out", r.out},
          {"sensors", summary},
          {"base", poseJson(simulation.robot().groundTruth())},
          {"state_hash", simulation.stateHash()}};
}

int cmdScan(const std::vector<std::string>& argv) {
  const ScanRequest r = parseScan(argv);
  const Scenario sc = loadScenario(r.robot, r.track);
  if (sc.robot->range_sensors.empty()) {
    throw InputError(sc.robot->yaml_file, 0, "the robot has no range sensors (sensors.range)");
  }
  sim::SimulationOptions opt;
  opt.seed = static_cast<uint64_t>(r.seed);
  opt.physics = r.physics.forRobot(*sc.robot, "scan");
  sim::Simulation simulation(sc.robot, sc.track, opt);
  sim::RangeSensors sensors(simulation, opt.seed);
  const int chosen = chooseSensor(sensors, r.only, sc.robot->name);
  std::vector<sim::RangeScan> scans;
  if (!collectScans(r, simulation, sensors, chosen, scans)) {
    std::cerr << "scan: error: the physics diverged at t = " << simulation.time() << " s\n";
    return 3;
  }
  writeReportFile(r.out, scanCsv(scans));
  std::cout << scanSummary(r, sc, simulation, sensors, chosen, scans).dump(2) << std::endl;
  return 0;
}

// CPU time of the scans at their default rates against the physics steps they ride on, measured
// in the same loop: the share the sensors add to a simulated second.
int benchScan(const std::vector<std::string>& argv) {
  Args args(argv, "bench scan");
  const double seconds = args.num("seconds", 4.0, 0.1, 3600.0);
  const long long reps = args.integer("reps", 3, 1, 1000);
  const std::string track = args.str("track", "outdoor");
  const PhysicsChoice choice = physicsArgs(args, "bench scan");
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
    const sim::PhysicsParams physics = choice.forRobot(*sc.robot, "bench scan");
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
           "time, both robots [--seconds S=4] [--reps N=3] [--track T=outdoor] [PHYSICS] "
           "[--json]",
           benchScan);

}  // namespace ebba::app
