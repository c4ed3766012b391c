// The physics options every command that simulates accepts: --physics, --step, --iterations,
// --stepper, --servo-damping, --sor, --warm-start, --sweep-order. Their defaults are the
// robot's own physics (robot.yaml `physics:`), so that a command states only what it changes.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/cli/cli.h"
#include "app/station/autonomous_mode.h"
#include "app/station/evaluation_pipeline.h"
#include "app/station/station.h"
#include "control/walking_controller.h"
#include "sim/world.h"

namespace ebba::app {

// The PHYSICS options as a command was given them. Each replaces one field of the robot's own
// physics (sim::robotPhysics: robot.yaml's `physics:` section over sim::PhysicsParams' defaults)
// or, with --physics rigid, of those defaults alone: 1 ms, 40 cold quickstep sweeps, the rigid
// velocity loop, the creation order, the setting every robot was first tuned and measured at.
struct PhysicsChoice {
  bool rigid = false;
  // The options given, in the form of robot.yaml's section: applied with sim::applyPhysicsSpec.
  PhysicsSpec spec;

  // `base` with the options given; InputError from `command` naming the options (with `prefix`,
  // "" or "baseline-") when the result asks for the warm start with a stiffer loop than it allows.
  sim::PhysicsParams over(const sim::PhysicsParams& base, const std::string& command,
                          const std::string& prefix = "") const;
  // The physics `robot` is simulated at by this command.
  sim::PhysicsParams forRobot(const RobotDescription& robot, const std::string& command,
                              const std::string& prefix = "") const;
};

// Reads --physics robot|rigid, --step S (s), --iterations N (quickstep), --stepper
// quickstep|exact, --servo-damping D (N m s/rad), --sor W, --warm-start on|off and --sweep-order
// creation|trunk (each with `prefix` before its name); throws InputError naming the option when
// a value is out of range.
// `rigid_by_default`: --physics defaults to rigid (a benchmark's baseline side).
PhysicsChoice physicsArgs(Args& args, const std::string& command, const std::string& prefix = "",
                          bool rigid_by_default = false);

// InputError from `command` unless sim::warmStartAllowed(p); `prefix` is that of the options
// that gave p ("" or "baseline-").
void checkWarmStart(const sim::PhysicsParams& p, const std::string& command,
                    const std::string& prefix = "");

// One line: "step 0.001 s, 10 iterations (quickstep, servo damping 30, warm start, swept from the
// trunk)".
std::string physicsSummary(const sim::PhysicsParams& p);

// The options that give `p` to another ebba command (every one, in full precision).
std::vector<std::string> physicsArgList(const sim::PhysicsParams& p);

// The usage line of those options.
std::string physicsUsage();

// The perception options of every command that evaluates: --perception sensed|ground-truth and
// --perception-pose truth|odometry (README: Perception). Throws InputError naming the option.
void perceptionArgs(Args& args, const std::string& command, EvaluationOptions& o);
// The options that give o's perception to another ebba command.
std::vector<std::string> perceptionArgList(const EvaluationOptions& o);
// Their usage line.
std::string perceptionUsage();

// The walking controller's options beyond the thesis (README: ebba walk): the lift guard,
// --lift-guard S (0 .. 10 s, 0 off) and --lift-guard-margin M (-0.1 .. 0.2 m), the EDR's
// inhibition rule, --edr-inhibition axes|corner, and the attitude and COM feedback gains,
// --attitude-gain K (0 .. 1) and --gravity-com-rate R (0 .. 20 1/s, 0 off), and --controller FILE,
// a controller file (control/controller_file.h) applied before the single options, which override
// it. Throws InputError naming the option, or the file, line and field.
void controllerArgs(Args& args, const std::string& command, control::ControllerOptions& o);
// The options that give o's controller options (those controllerArgs reads, in full precision) to
// another ebba command.
std::vector<std::string> controllerArgList(const control::ControllerOptions& o);

// --follow-hold C (0 .. 10): the step cycles the trajectory follower holds each command for while
// no experience is kept (StationOptions::follow_hold_driving_cycles; not given: the robot's,
// robot.yaml `follower: hold_cycles`; recording and learning hold follow_hold_cycles, 2). Throws
// InputError naming the option.
void followArgs(Args& args, StationOptions& o);
// --max-velocity VX (RobotDescription::kMinFollowVelocity .. kMaxFollowVelocity m/s): the
// follower's top speed; not given: nullopt, the robot's (robot.yaml `follower: max_velocity_x`).
std::optional<double> maxVelocityArg(Args& args);

// The configurators' options of `ebba run` and `experiment fixed-vs-adaptive` (README: ebba
// run), those of the table app/station/configurator_options.h shares with the station (--k,
// --merge, --velocity-source, the model-based search's --optimizer, --budget-s, ...). Options
// not given keep o's values (--wait-for-evaluation is `ebba run`'s alone: it changes the
// follower's hold). Throws InputError from `command` naming the option.
void configuratorArgs(Args& args, const std::string& command, AutonomousOptions& o);

// "quickstep" or "exact".
std::string stepperName(sim::Stepper s);

// "creation" or "trunk" (sim::SweepOrder).
std::string sweepOrderName(sim::SweepOrder o);
// Reads --OPTION creation|trunk (`fallback` when it is not given); InputError from `command`
// naming the option for any other value.
sim::SweepOrder sweepOrderArg(Args& args, const std::string& option, sim::SweepOrder fallback,
                              const std::string& command);

}  // namespace ebba::app
