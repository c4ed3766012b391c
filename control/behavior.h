// The behavior b: the 19 adaptable parameters of the modular CPG (thesis 3.3 and Appendix
// "Target Application Inputs and Outputs"), and the per-robot schema (units, limits, defaults
// from the robot YAML) that validates and clamps them.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/robot_description.h"
#include "core/yaml_reader.h"

namespace ebba::control {

// The parameters in the order of the thesis' Appendix; this order is used everywhere (vectors,
// knowledge-base columns, panels).
enum class Param : int {
  body_rot_roll,
  body_rot_pitch,
  body_rot_yaw,
  body_shift_x,
  body_shift_y,
  body_shift_z,
  com_cpg_scale,
  phase_shift,
  phase_shortage,
  step_length_x,
  step_length_y,
  step_length_z,
  step_base_x,
  step_base_y,
  t_cycle,
  t_down,
  t_lift,
  t_shift,
  turn_rate,
};
constexpr int kBehaviorSize = 19;

struct ParamInfo {
  const char* name;
  const char* unit;
  const char* description;
};
// Name, unit and meaning of every parameter (thesis Appendix).
const std::array<ParamInfo, kBehaviorSize>& paramInfo();
// -1 if the name is not a behavior parameter.
int paramIndex(const std::string& name);

struct Behavior {
  std::array<double, kBehaviorSize> values{};
  double& operator[](Param p) { return values[static_cast<int>(p)]; }
  double operator[](Param p) const { return values[static_cast<int>(p)]; }
  double& operator[](int i) { return values[i]; }
  double operator[](int i) const { return values[i]; }
  bool operator==(const Behavior& o) const { return values == o.values; }
  bool operator!=(const Behavior& o) const { return !(*this == o); }
};

struct ParamLimits {
  double min = 0.0, max = 0.0, def = 0.0;
};

// A parameter that was outside its limits, and what was requested.
struct ClampReport {
  std::string name;
  double requested = 0.0, applied = 0.0;
};

class BehaviorSchema {
 public:
  BehaviorSchema() = default;
  // From the robot YAML's `behavior:` section (name: [min, max, default], all 19 required).
  static BehaviorSchema fromRobot(const RobotDescription& robot);
  static BehaviorSchema fromYaml(const YamlNode& section);

  const ParamLimits& limits(int i) const { return limits_[i]; }
  const ParamLimits& limits(Param p) const { return limits_[static_cast<int>(p)]; }
  Behavior defaults() const;
  // Clamps every value into its limits; appends what was out of range to `report`.
  Behavior clamp(const Behavior& b, std::vector<ClampReport>* report = nullptr) const;
  // A behavior preset (YAML map name: value); missing parameters take `base`. Unknown names
  // and non-numbers are errors naming the file and line; out-of-range values are clamped and
  // reported.
  Behavior fromPreset(const YamlNode& preset, const Behavior& base,
                      std::vector<ClampReport>* report = nullptr) const;
  Behavior loadPreset(const std::string& file, std::vector<ClampReport>* report = nullptr) const;
  // The preset YAML text of a behavior (every parameter, with units as comments).
  std::string toPresetYaml(const Behavior& b) const;
  // Values normalized to [0, 1] over the limits (for similarity and the panels).
  double normalize(int i, double v) const;

 private:
  std::array<ParamLimits, kBehaviorSize> limits_{};
};

}  // namespace ebba::control
