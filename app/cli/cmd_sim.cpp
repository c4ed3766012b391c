// ebba sim: the robot holds its stand pose on a track; a check of the physics and its speed.
#include <chrono>
#include <iostream>

#include "app/cli/cli.h"
#include "app/cli/physics_args.h"
#include "app/station/scenario.h"
#include "control/behavior.h"
#include "core/input_error.h"
#include "sim/simulation.h"

namespace ebba::app {
namespace {

int cmdSim(const std::vector<std::string>& argv) {
  Args args(argv, "sim");
  const std::string robot = args.required("robot");
  const std::string track = args.required("track");
  const double duration = args.num("duration", 5.0, 0.001, 86400.0);
  const long long seed = args.integer("seed", 0, 0, (1LL << 53));
  const PhysicsChoice choice = physicsArgs(args, "sim");
  args.finish();

  const Scenario sc = loadScenario(robot, track);
  const sim::PhysicsParams physics = choice.forRobot(*sc.robot, "sim");
  const double step = physics.step_s;
  // The stand needs no behavior, so a robot folder without one (an arm, a physics test rig) is
  // simulated, with a warning that it cannot walk; an invalid behavior section (a NaN limit) is
  // an error here rather than on the first walk.
  if (sc.robot->extra.count("behavior")) {
    control::BehaviorSchema::fromRobot(*sc.robot);
  } else {
    std::cerr << "sim: warning: " << sc.robot->yaml_file
              << " has no 'behavior' section: the robot can stand here but not walk\n";
  }
  sim::SimulationOptions opt;
  opt.seed = static_cast<uint64_t>(seed);
  opt.physics = physics;
  sim::Simulation simulation(sc.robot, sc.track, opt);
  const sim::BaseState start = simulation.robot().groundTruth();
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = simulation.run(duration);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const sim::BaseState end = simulation.robot().groundTruth();
  nlohmann::json out = {
      {"robot", sc.robot->name},
      {"track", sc.track->name},
      {"seed", seed},
      {"sim_time_s", simulation.time()},
      {"wall_time_s", wall},
      {"real_time_factor", wall > 0.0 ? simulation.time() / wall : 0.0},
      {"physics_step_s", step},
      {"iterations", physics.iterations},
      {"stepper", stepperName(physics.stepper)},
      {"servo_damping", physics.servo_damping},
      {"warm_start", physics.warm_start},
      {"sweep_order", sweepOrderName(physics.sweep_order)},
      {"base_start", poseJson(start)},
      {"base_end", poseJson(end)},
      {"max_penetration_m", simulation.maxPenetration()},
      {"diverged", simulation.diverged()},
      {"state_hash", simulation.stateHash()},
  };
  std::cout << out.dump(2) << std::endl;
  if (!ok) {
    std::cerr << "sim: error: the physics diverged at t = " << simulation.time()
              << " s (NaN or exploding velocities); try a smaller --step or more --iterations\n";
    return 3;
  }
  return 0;
}

}  // namespace

EBBA_COMMAND(
    "sim", "the robot holds its stand pose on a track; prints JSON",
    "ebba sim --robot R --track T [--duration S=5] [--seed N=0]\n"
    "         " +
        physicsUsage() +
        "\n"
        "  R: a shipped robot (hexapod, quadruped) or a robot folder; T: a shipped track\n"
        "  (flat, drc, indoor, outdoor) or a track YAML file. Exit status 3 if the physics\n"
        "  diverged.",
    cmdSim);

}  // namespace ebba::app
