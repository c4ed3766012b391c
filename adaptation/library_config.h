// LibraryConfig: the human-edited configuration of one behavior library (thesis 4.2): its robot,
// actions with their targets, motion controllers, setups, behavior limits and defaults, which
// parameters are adaptable, and the normalization limits of the context and performance features.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "adaptation/features.h"
#include "control/behavior.h"
#include "core/yaml_reader.h"

namespace ebba::adaptation {

struct FeatureLimits {
  double min = 0.0, max = 1.0;
};

// What an action does with a performance feature (thesis 1.2, 3.4): a commanded target
// (velocities, posture), a meta target whose target value is its best limit (maximize: the
// upper limit, minimize: the lower one), or nothing (not part of the action).
enum class TargetKind { None, Commanded, Maximize, Minimize };

struct ActionConfig {
  std::string name, description;
  std::vector<std::string> motion_controllers;  // those that realize the action
  std::array<TargetKind, kPerformanceSize> targets{};
};

struct MotionControllerConfig {
  std::string name, description;
};

struct SetupConfig {
  std::string name, description;
  char code = 'S';  // the setup letter of a knowledge-base identifier (Table 4.1: S, R)
};

class LibraryConfig {
 public:
  std::string robot;     // robot folder name ("hexapod")
  char id_prefix = 'X';  // robot letter of knowledge-base identifiers (Table 4.1: S, C)
  std::string description;
  std::vector<ActionConfig> actions;
  std::vector<MotionControllerConfig> motion_controllers;
  std::vector<SetupConfig> setups;
  // Behavior limits and defaults (thesis 4.2): the robot's schema, optionally narrowed for
  // exploration and with other defaults.
  control::BehaviorSchema behavior;
  std::array<bool, control::kBehaviorSize> adaptable{};
  std::array<FeatureLimits, kContextSize> context_limits{};
  std::array<FeatureLimits, kPerformanceSize> performance_limits{};

  // Parses a library YAML document. `robot_schema` gives the limits and defaults the library may
  // narrow; with nullptr (a self-contained library file) the `behavior.limits` section must list
  // all 19 parameters as [min, max, default]. Every error is an InputError with file and line.
  static LibraryConfig fromYaml(const YamlNode& root, const control::BehaviorSchema* robot_schema);
  // Loads a file; the robot's schema comes from its robot folder (resolveRobotDir(robot)).
  static LibraryConfig loadFile(const std::string& file);
  static LibraryConfig loadString(const std::string& text, const std::string& name);
  // The configuration file of a robot: library.yaml in its robot folder (a robot of one's own;
  // `ebba robot init` writes it), else the shipped resources/libraries/<robot>.yaml.
  static std::string fileFor(const std::string& robot);
  // The configuration of a robot of one's own: the shipped one of the nearest kind (hexapod for
  // six or more legs, else quadruped) with the robot's name, letter and behavior limits, and the
  // body-height limits around its stand height. Written by `ebba robot init`.
  static LibraryConfig derivedFor(const RobotDescription& robot);

  // A complete, self-contained YAML document (all 19 limits and defaults listed) that
  // fromYaml(…, nullptr) reads back to an equal configuration; stored inside library files.
  std::string toYaml() const;

  const ActionConfig* findAction(const std::string& name) const;
  const MotionControllerConfig* findMotionController(const std::string& name) const;
  const SetupConfig* findSetup(const std::string& name) const;
  int adaptableCount() const;

  // The target value of every performance feature for `action`: the commanded value for
  // commanded targets, the best limit for meta targets, NaN for features outside the action.
  Performance targetValues(const std::string& action, const Performance& commanded) const;
  // Normalized to [0, 1] over the library's limits (not clamped).
  double normalizeContext(int i, double v) const;
  double normalizePerformance(int i, double v) const;
};

const char* targetKindName(TargetKind k);

}  // namespace ebba::adaptation
