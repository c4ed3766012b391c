// The physics options every command that simulates accepts: --step, --iterations, --stepper,
// --servo-damping.
// Their defaults are sim::PhysicsParams' own, so that a command states only what it changes.
#pragma once

#include <string>
#include <vector>

#include "app/cli/cli.h"
#include "sim/world.h"

namespace ebba::app {

// Reads --step S (s), --iterations N (quickstep), --stepper quickstep|exact and
// --servo-damping D (N m s/rad); throws InputError naming the option when a value is out of
// range.
sim::PhysicsParams physicsArgs(Args& args, const std::string& command);

// The options that give `p` to another ebba command (every one, in full precision).
std::vector<std::string> physicsArgList(const sim::PhysicsParams& p);

// The usage line of those options, with the current defaults.
std::string physicsUsage();

// "quickstep" or "exact".
std::string stepperName(sim::Stepper s);

}  // namespace ebba::app
