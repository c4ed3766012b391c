#include "app/cli/physics_args.h"

#include <cstdio>

#include "control/controller_file.h"
#include "core/input_error.h"

namespace ebba::app {

sim::PhysicsParams physicsArgs(Args& args, const std::string& command) {
  sim::PhysicsParams p;
  p.step_s = args.num("step", p.step_s, 1e-5, 0.01);
  const long long iterations = args.integer("iterations", p.iterations, 1, 1000);
  const std::string stepper = args.str("stepper", stepperName(p.stepper));
  p.servo_damping = args.num("servo-damping", p.servo_damping);
  p.sor_w = args.num("sor", p.sor_w);
  p.warm_start = args.onOff("warm-start", p.warm_start);
  p.sweep_order = sweepOrderArg(args, "sweep-order", p.sweep_order, command);
  checkWarmStart(p, command);
  if (!(p.sor_w > 0.0) || p.sor_w >= 2.0) throw InputError(command + ": --sor must be in (0, 2)");
  if (!(p.servo_damping > 0.0))
    throw InputError(command + ": --servo-damping must be > 0 (N m s/rad)");
  if (!(p.step_s > 0.0) || p.step_s > 0.01)
    throw InputError(command + ": --step must be in (0, 0.01] s");
  if (iterations < 1 || iterations > 1000)
    throw InputError(command + ": --iterations must be 1..1000");
  p.iterations = static_cast<int>(iterations);
  if (stepper == "quickstep") {
    p.stepper = sim::Stepper::QuickStep;
  } else if (stepper == "exact") {
    p.stepper = sim::Stepper::Exact;
  } else {
    throw InputError(command + ": --stepper must be quickstep or exact, got '" + stepper + "'");
  }
  return p;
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

std::string physicsUsage() {
  const sim::PhysicsParams p;
  char buf[260];
  std::snprintf(buf, sizeof buf,
                "[--step S=%g] [--iterations N=%d] [--stepper quickstep|exact] "
                "[--servo-damping D=%g] [--sor W=%g] [--warm-start on|off=%s] "
                "[--sweep-order creation|trunk=%s]",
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
