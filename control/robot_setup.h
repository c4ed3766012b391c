// RobotSetup: what `ebba robot init` derives from a bare URDF so that a new robot walks without
// code: which chains are legs and in which order, the feet, a stand pose with every foot at the
// stand height (damped least-squares IK of LegChain), behavior limits and defaults that fit the
// leg geometry and the joint limits, drive and power figures; and the reachability checks of
// `ebba robot check`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "control/behavior.h"
#include "core/robot_description.h"

namespace ebba::control {

struct RobotSetupOptions {
  double stand_height = 0.0;  // m, body origin above ground; 0 = derived from the legs
  // Share of a leg's deepest reach (straight below its stand foot point) used for standing:
  // deep enough for a level body, shallow enough to leave stroke for stepping.
  double stand_depth_share = 0.75;
};

// One derived value and why it is what it is (the comment written next to it in robot.yaml).
struct DerivedValue {
  std::string key, why;
};

struct RobotSetup {
  // The URDF's links and joints with legs, stand pose and stand height, and the derived power
  // model (robot.power: one drive class per distinct effort and velocity limit) and scoring limits.
  RobotDescription robot;
  std::array<ParamLimits, kBehaviorSize> behavior{};
  std::array<std::string, kBehaviorSize> behavior_why{};
  double max_tilt_deg = 45.0;
  std::vector<std::string> notes;  // what was found and skipped (printed, and in the YAML header)
  std::vector<DerivedValue> derived;
};

// Derives everything from a description read by loadUrdfDescription (links and joints only).
// Throws std::invalid_argument naming the chain or link when no walking robot can be made of
// it (fewer than two legs, a leg whose end has no sphere collision, no reachable stand pose).
RobotSetup setupRobot(const RobotDescription& urdf, const RobotSetupOptions& options = {});

// robot.yaml text for a setup: every field loadRobotDescription reads, each derived value with
// a comment saying how it was derived. urdf_ref is the `urdf:` entry (relative to the folder).
std::string robotYaml(const RobotSetup& setup, const std::string& urdf_ref);

// Reachability of a complete robot (robot.yaml loaded): the stand pose and the extremes of the
// behavior limits, each checked by IK of every leg.
struct ReachCheck {
  std::string what;
  bool ok = false;
  double worst_error_m = 0.0;  // largest IK miss over the legs
  std::string worst_leg;
};
std::vector<ReachCheck> checkReachability(const RobotDescription& robot,
                                          const BehaviorSchema& schema);

}  // namespace ebba::control
