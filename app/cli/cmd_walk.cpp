// ebba walk: the robot walks a track with a behavior, at a commanded velocity or following the
// track's path; prints what it achieved against eq. 3.9.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/cli/walk_trace.h"
#include "app/station/session.h"
#include "app/station/walk_stats.h"
#include "core/input_error.h"
#include "core/units.h"

namespace ebba::app {
namespace {

struct WalkRequest {
  std::string robot, track, behavior, report, trace;
  bool follow = false;
  control::VelocityCommand velocity;
  double duration = 30.0;
  long long seed = 0;
  bool edr = true;
  PhysicsChoice physics;
  SessionOptions session;
};

WalkRequest parse(const std::vector<std::string>& argv) {
  Args args(argv, "walk");
  WalkRequest r;
  r.robot = args.required("robot");
  r.track = args.required("track");
  r.behavior = args.str("behavior", "default");
  r.follow = args.flag("follow-path");
  const bool hasVelocity = args.has("velocity");
  const std::vector<double> v =
      hasVelocity ? args.nums("velocity", 3) : std::vector<double>{0, 0, 0};
  r.velocity = {v[0], v[1], deg2rad(v[2])};
  r.duration = args.num("duration", 30.0, 0.001, 86400.0);
  r.seed = args.integer("seed", 0, 0, (1LL << 53));
  r.report = args.str("report", "");
  r.trace = args.str("trace", "");
  r.edr = !args.flag("no-edr");
  StationOptions& so = r.session.station;
  perceptionArgs(args, "walk", so.evaluation);
  controllerArgs(args, "walk", so.control);
  followArgs(args, so);
  r.physics = physicsArgs(args, "walk");
  args.finish();
  if (r.follow == hasVelocity)
    throw InputError("walk: give exactly one of --velocity and --follow-path");
  // A velocity command beyond any walking robot's reach is a typo, not a request.
  if (!(std::fabs(v[0]) <= 1.0) || !(std::fabs(v[1]) <= 1.0) || !(std::fabs(v[2]) <= 180.0))
    throw InputError(
        "walk: --velocity: |vx|, |vy| must be at most 1 m/s and |vrot| at most 180 deg/s");
  so.sim.seed = static_cast<uint64_t>(r.seed);
  so.control.edr = r.edr;
  so.reset_on_failure = false;  // report where and how often it fell, without help
  return r;
}

// The report, and whether the physics diverged.
nlohmann::json compute(const WalkRequest& r, bool& diverged) {
  const Scenario sc = loadScenario(r.robot, r.track);
  SessionOptions so = r.session;
  so.station.sim.physics = r.physics.forRobot(*sc.robot, "walk");
  Session session(sc, so);
  Station& station = session.station();
  const auto& schema = station.controller().schema();
  control::Behavior behavior = schema.defaults();
  std::vector<control::ClampReport> clamped;
  if (r.behavior != "default") behavior = schema.loadPreset(r.behavior, &clamped);
  // The applied behavior at once: no blend time for the first step.
  station.controller().setBehaviorImmediately(behavior);
  session.apply(command::SetBehavior{behavior});
  for (const auto& c : clamped) {
    std::cerr << "walk: " << c.name << " = " << c.requested << " is outside its limits; using "
              << c.applied << "\n";
  }
  if (r.follow) {
    session.apply(command::FollowPath{true});
  } else {
    for (const auto& c : station.setVelocity(r.velocity)) {
      std::cerr << "walk: the command needs " << c.name << " = " << c.requested
                << ", outside its limits; using " << c.applied << "\n";
    }
  }
  WalkStats stats(station, r.follow);
  WalkTrace trace(r.trace);
  const auto t0 = std::chrono::steady_clock::now();
  const Session::DriveResult res = session.drive(r.duration, r.follow, [&](Session& s) {
    stats.sample(s.station());
    trace.sample(s.station());
  });
  stats.sample(station);
  trace.sample(station);
  trace.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  diverged = res.diverged;
  nlohmann::json out = stats.report(station);
  out["robot"] = sc.robot->name;
  out["track"] = sc.track->name;
  out["seed"] = r.seed;
  out["mode"] = r.follow ? "follow-path" : "velocity";
  if (r.follow) {
    out["follow_hold_cycles"] = station.followHoldCycles();
    out["max_velocity"] = station.follower().options().max_velocity_x;
  }
  out["wall_time_s"] = wall;
  out["real_time_factor"] = wall > 0.0 ? station.time() / wall : 0.0;
  out["diverged"] = station.diverged();
  out["edr"] = r.edr;
  out["controller"] = controllerJson(r.session.station.control);
  out["physics"] = physicsJson(*so.station.sim.physics);
  return out;
}

int cmdWalk(const std::vector<std::string>& argv) {
  const WalkRequest r = parse(argv);
  bool diverged = false;
  const nlohmann::json out = compute(r, diverged);
  std::cout << out.dump(2) << std::endl;
  if (!r.report.empty()) writeReportFile(r.report, out);
  if (diverged) {
    std::cerr << "walk: error: the physics diverged at t = " << out["sim_time_s"] << " s\n";
    return 3;
  }
  return 0;
}

}  // namespace

EBBA_COMMAND("walk", "walk a track at a velocity or along its path; prints JSON",
             "ebba walk --robot R --track T [--behavior default|FILE.yaml]\n"
             "          (--velocity vx,vy,vrot | --follow-path [--max-velocity VX]\n"
             "          [--follow-hold C])\n"
             "          [--duration S=30] [--seed N=0] [--report out.json] [--trace out.csv]\n"
             "          [--no-edr] [--edr-inhibition axes|corner] [--lift-guard S=0]\n"
             "          [--lift-guard-margin M=0.02] [--attitude-gain K=0]\n"
             "          [--gravity-com-rate R=1] [--controller FILE]\n"
             "          [--perception sensed|ground-truth] [--perception-pose truth|odometry]\n"
             "          [PHYSICS: --physics robot|rigid, --step ... as ebba sim --help]\n"
             "  --max-velocity VX: the follower's top forward speed, m/s (default: the robot's,\n"
             "  robot.yaml follower: max_velocity_x; the hexapod's 0.15, else 0.1).\n"
             "  --follow-hold C: each follower command is held C step cycles plus the blend\n"
             "  (default: the robot's, robot.yaml follower: hold_cycles, 0.5; 2 while\n"
             "  recording: whole cycles of one behavior are evaluated).\n"
             "  vx, vy in m/s, vrot in deg/s. The step lengths and turn rate for the velocity\n"
             "  come from the inverse of eq. 3.9 at the behavior's t_cycle and t_shift.\n"
             "  --trace writes one CSV row per control period: t_s, x, y, z, roll_deg,\n"
             "  pitch_deg, yaw_deg, vx_cmd, vrot_cmd_deg, stance_feet, belly_contact,\n"
             "  leg_contact, tipped, falls, legs (per leg its phase: S stance, L lift, H shift,\n"
             "  D down; upper case in contact; '!' after it where the IK missed).\n"
             "  --lift-guard S: a due lift waits, at most S s, while the loaded stance feet\n"
             "  that would remain do not hold the gravity-projected COM inside their support\n"
             "  polygon by M m (where three or more legs stay standing; 0: off, the thesis).\n"
             "  --edr-inhibition: the EDR's inhibition by the inclination error: axes (the\n"
             "  thesis' eq. 3.10, each axis by itself) or corner (by how high each leg's\n"
             "  corner of the body is).\n"
             "  --attitude-gain K: the share of the inclination error (eq. 3.10) the frame\n"
             "  transform of eq. 3.1 corrects (0: the open-loop posture, 1: the foot targets in\n"
             "  the measured attitude). --gravity-com-rate R: the rate (1/s; 0 off) of the\n"
             "  stability controller's feedback that holds the gravity-projected COM over the\n"
             "  support (3.3.3: the body shifts uphill on an incline).\n"
             "  --controller FILE: a controller file, a YAML map of edr_inhibition,\n"
             "  lift_guard_s, lift_guard_margin, attitude_gain and gravity_com_rate (e.g.\n"
             "  resources/controllers/quadruped_rough.yaml); the options above override it.",
             cmdWalk);

}  // namespace ebba::app
