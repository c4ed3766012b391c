#include "app/cli/physics_args.h"

#include <cstdio>

#include "app/station/configurator_options.h"
#include "control/controller_file.h"
#include "core/input_error.h"

namespace ebba::app {

PhysicsChoice physicsArgs(Args& args, const std::string& command, const std::string& prefix,
                          bool rigid_by_default) {
  PhysicsChoice c;
  const auto opt = [&](const char* name) { return prefix + name; };
  const std::string base = args.str(opt("physics"), rigid_by_default ? "rigid" : "robot");
  if (base != "robot" && base != "rigid") {
    throw InputError(command + ": --" + opt("physics") + " must be robot or rigid, got '" + base +
                     "'");
  }
  c.rigid = base == "rigid";
  PhysicsSpec& p = c.spec;
  if (args.has(opt("step"))) p.step_s = args.num(opt("step"), 0.0, 1e-5, 0.01);
  if (args.has(opt("iterations")))
    p.iterations = static_cast<int>(args.integer(opt("iterations"), 0, 1, 1000));
  if (args.has(opt("stepper"))) {
    p.stepper = args.str(opt("stepper"), "");
    if (*p.stepper != "quickstep" && *p.stepper != "exact") {
      throw InputError(command + ": --" + opt("stepper") + " must be quickstep or exact, got '" +
                       *p.stepper + "'");
    }
  }
  if (args.has(opt("servo-damping"))) {
    p.servo_damping = args.num(opt("servo-damping"), 0.0);
    if (!(*p.servo_damping > 0.0))
      throw InputError(command + ": --" + opt("servo-damping") + " must be > 0 (N m s/rad)");
  }
  if (args.has(opt("sor"))) {
    p.sor = args.num(opt("sor"), 0.0);
    if (!(*p.sor > 0.0) || *p.sor >= 2.0)
      throw InputError(command + ": --" + opt("sor") + " must be in (0, 2)");
  }
  if (args.has(opt("warm-start"))) p.warm_start = args.onOff(opt("warm-start"), false);
  if (args.has(opt("sweep-order"))) {
    p.sweep_order =
        sweepOrderName(sweepOrderArg(args, opt("sweep-order"), sim::SweepOrder::Creation, command));
  }
  return c;
}

sim::PhysicsParams PhysicsChoice::over(const sim::PhysicsParams& base, const std::string& command,
                                       const std::string& prefix) const {
  const sim::PhysicsParams p = sim::applyPhysicsSpec(base, spec);
  if (sim::warmStartAllowed(p)) return p;
  if (spec.warm_start) checkWarmStart(p, command, prefix);
  char buf[320];
  // The warm start comes from the robot's physics and the loop from the command line.
  std::snprintf(buf, sizeof buf,
                ": --%sservo-damping %g is stiffer than the warm start of the robot's physics "
                "allows (%g or less); add --%swarm-start off, or --%sphysics rigid",
                prefix.c_str(), p.servo_damping, sim::kWarmStartMaxServoDamping, prefix.c_str(),
                prefix.c_str());
  throw InputError(command + buf);
}

void checkWarmStart(const sim::PhysicsParams& p, const std::string& command,
                    const std::string& prefix) {
  if (sim::warmStartAllowed(p)) return;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                ": --%swarm-start on needs the compliant velocity loop, --%sservo-damping %g or "
                "less (got %g)",
                prefix.c_str(), prefix.c_str(), sim::kWarmStartMaxServoDamping, p.servo_damping);
  throw InputError(command + buf);
}

sim::PhysicsParams PhysicsChoice::forRobot(const RobotDescription& robot,
                                           const std::string& command,
                                           const std::string& prefix) const {
  return over(rigid ? sim::PhysicsParams{} : sim::robotPhysics(robot), command, prefix);
}

std::string physicsSummary(const sim::PhysicsParams& p) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "step %g s, %d iterations (%s, servo damping %g%s%s)", p.step_s,
                p.iterations, stepperName(p.stepper).c_str(), p.servo_damping,
                p.warm_start ? ", warm start" : "",
                p.sweep_order == sim::SweepOrder::Trunk ? ", swept from the trunk" : "");
  return buf;
}

std::string physicsUsage() {
  const sim::PhysicsParams p;
  char buf[420];
  std::snprintf(buf, sizeof buf,
                "[--physics robot|rigid=robot] [--step S] [--iterations N] "
                "[--stepper quickstep|exact] [--servo-damping D] [--sor W] [--warm-start on|off] "
                "[--sweep-order creation|trunk] (each over the robot's robot.yaml physics; rigid: "
                "--step %g --iterations %d --servo-damping %g --sor %g --warm-start %s "
                "--sweep-order %s)",
                p.step_s, p.iterations, p.servo_damping, p.sor_w, p.warm_start ? "on" : "off",
                sweepOrderName(p.sweep_order).c_str());
  return buf;
}

namespace {
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return std::string(buf);
}
}  // namespace

std::vector<std::string> physicsArgList(const sim::PhysicsParams& p) {
  return {"--step",          num(p.step_s),
          "--iterations",    std::to_string(p.iterations),
          "--stepper",       stepperName(p.stepper),
          "--servo-damping", num(p.servo_damping),
          "--sor",           num(p.sor_w),
          "--warm-start",    p.warm_start ? "on" : "off",
          "--sweep-order",   sweepOrderName(p.sweep_order)};
}

void perceptionArgs(Args& args, const std::string& command, EvaluationOptions& o) {
  const std::string perception = args.str("perception", perceptionName(o.perception));
  if (!parsePerception(perception, &o.perception)) {
    throw InputError(command + ": --perception must be sensed or ground-truth, got '" + perception +
                     "'");
  }
  const std::string pose = args.str("perception-pose", perceptionPoseName(o.perception_pose));
  if (!parsePerceptionPose(pose, &o.perception_pose)) {
    throw InputError(command + ": --perception-pose must be truth or odometry, got '" + pose + "'");
  }
  if (o.perception_pose == PerceptionPose::Odometry && o.perception != Perception::Sensed) {
    throw InputError(command +
                     ": --perception-pose odometry places sensed points; add --perception sensed");
  }
}

std::vector<std::string> perceptionArgList(const EvaluationOptions& o) {
  return {"--perception", perceptionName(o.perception), "--perception-pose",
          perceptionPoseName(o.perception_pose)};
}

std::string perceptionUsage() {
  const EvaluationOptions o;
  return std::string("[--perception sensed|ground-truth=") + perceptionName(o.perception) +
         "] [--perception-pose truth|odometry=" + perceptionPoseName(o.perception_pose) + "]";
}

void followArgs(Args& args, StationOptions& o) {
  if (args.has("follow-hold"))
    o.follow_hold_driving_cycles = args.num("follow-hold", 0.5, 0.0, 10.0);
  o.follow_max_velocity_x = maxVelocityArg(args);
}

void configuratorArgs(Args& args, const std::string& command, AutonomousOptions& o) {
  // One parser for every front end (app/station/configurator_options.h); Args marks each option
  // it hands over as consumed.
  parseConfiguratorOptions(
      [&args](const ConfiguratorOption& opt) -> std::optional<std::string> {
        if (!opt.value_name)
          return args.flag(opt.name) ? std::optional<std::string>("") : std::nullopt;
        if (!args.has(opt.name)) return std::nullopt;
        return args.str(opt.name, "");
      },
      command, o);
}

std::optional<double> maxVelocityArg(Args& args) {
  if (!args.has("max-velocity")) return std::nullopt;
  return args.num("max-velocity", 0.1, RobotDescription::kMinFollowVelocity,
                  RobotDescription::kMaxFollowVelocity);
}

void controllerArgs(Args& args, const std::string& command, control::ControllerOptions& o) {
  using namespace control;
  // A controller file first, then the options given one by one on top of it.
  const std::string file = args.str("controller", "");
  if (!file.empty()) applyControllerFile(file, o);
  o.lift_guard_s = args.num("lift-guard", o.lift_guard_s, kLiftGuardRange.lo, kLiftGuardRange.hi);
  o.lift_guard_margin = args.num("lift-guard-margin", o.lift_guard_margin, kLiftGuardMarginRange.lo,
                                 kLiftGuardMarginRange.hi);
  o.attitude_gain =
      args.num("attitude-gain", o.attitude_gain, kAttitudeGainRange.lo, kAttitudeGainRange.hi);
  o.gravity_com_rate = args.num("gravity-com-rate", o.gravity_com_rate, kGravityComRateRange.lo,
                                kGravityComRateRange.hi);
  const std::string rule = args.str("edr-inhibition", control::edrInhibitionName(o.edr_inhibition));
  if (!control::parseEdrInhibition(rule, &o.edr_inhibition)) {
    throw InputError(command + ": --edr-inhibition must be axes or corner, got '" + rule + "'");
  }
}

std::vector<std::string> controllerArgList(const control::ControllerOptions& o) {
  return {"--edr-inhibition",    control::edrInhibitionName(o.edr_inhibition),
          "--lift-guard",        num(o.lift_guard_s),
          "--lift-guard-margin", num(o.lift_guard_margin),
          "--attitude-gain",     num(o.attitude_gain),
          "--gravity-com-rate",  num(o.gravity_com_rate)};
}

std::string stepperName(sim::Stepper s) {
  return s == sim::Stepper::Exact ? "exact" : "quickstep";
}

std::string sweepOrderName(sim::SweepOrder o) {
  return o == sim::SweepOrder::Trunk ? "trunk" : "creation";
}

sim::SweepOrder sweepOrderArg(Args& args, const std::string& option, sim::SweepOrder fallback,
                              const std::string& command) {
  const std::string v = args.str(option, sweepOrderName(fallback));
  if (v == "creation") return sim::SweepOrder::Creation;
  if (v == "trunk") return sim::SweepOrder::Trunk;
  throw InputError(command + ": --" + option + " must be creation or trunk, got '" + v + "'");
}

}  // namespace ebba::app
