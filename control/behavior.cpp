#include "control/behavior.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/input_error.h"

namespace ebba::control {

const std::array<ParamInfo, kBehaviorSize>& paramInfo() {
  static const std::array<ParamInfo, kBehaviorSize> info = {{
      {"body_rot_roll", "rad", "desired body roll"},
      {"body_rot_pitch", "rad", "desired body pitch"},
      {"body_rot_yaw", "rad", "desired body yaw"},
      {"body_shift_x", "m", "desired body shift in longitudinal direction"},
      {"body_shift_y", "m", "desired body shift in lateral direction"},
      {"body_shift_z", "m", "desired body height"},
      {"com_cpg_scale", "", "desired scale of the walking gait specific body shifts"},
      {"phase_shift", "", "desired phase shift of the diagonal limbs"},
      {"phase_shortage", "", "desired shortage of the lift and down phase"},
      {"step_length_x", "m", "desired longitudinal step length"},
      {"step_length_y", "m", "desired lateral step length"},
      {"step_length_z", "m", "desired step height"},
      {"step_base_x", "m", "desired distance between front and rear limbs"},
      {"step_base_y", "m", "desired distance between left and right limbs"},
      {"t_cycle", "s", "desired time of a complete step cycle"},
      {"t_down", "", "desired portion of step cycle to lower the limb"},
      {"t_lift", "", "desired portion of step cycle to lift the limb"},
      {"t_shift", "", "desired portion of step cycle to shift the limb"},
      {"turn_rate", "rad", "desired turn angle within a step cycle"},
  }};
  return info;
}

int paramIndex(const std::string& name) {
  const auto& info = paramInfo();
  for (int i = 0; i < kBehaviorSize; ++i) {
    if (name == info[i].name) return i;
  }
  return -1;
}

BehaviorSchema BehaviorSchema::fromRobot(const RobotDescription& robot) {
  auto it = robot.extra.find("behavior");
  if (it == robot.extra.end()) {
    throw InputError(robot.yaml_file, 0,
                     "missing field 'behavior' (the 19 behavior parameters: [min, max, default])");
  }
  return fromYaml(it->second);
}

BehaviorSchema BehaviorSchema::fromYaml(const YamlNode& section) {
  BehaviorSchema s;
  std::vector<std::string> names;
  for (const auto& p : paramInfo()) names.push_back(p.name);
  section.requireKnownKeys(names);
  for (int i = 0; i < kBehaviorSize; ++i) {
    const YamlNode n = section[paramInfo()[i].name];
    const auto v = n.asDoubles(3);
    if (!(v[0] <= v[1])) n.fail("min must not exceed max");
    if (v[2] < v[0] || v[2] > v[1]) n.fail("default outside [min, max]");
    s.limits_[i] = {v[0], v[1], v[2]};
  }
  return s;
}

Behavior BehaviorSchema::defaults() const {
  Behavior b;
  for (int i = 0; i < kBehaviorSize; ++i) b[i] = limits_[i].def;
  return b;
}

Behavior BehaviorSchema::clamp(const Behavior& b, std::vector<ClampReport>* report) const {
  Behavior out = b;
  for (int i = 0; i < kBehaviorSize; ++i) {
    double v = b[i];
    if (!std::isfinite(v)) v = limits_[i].def;
    out[i] = std::clamp(v, limits_[i].min, limits_[i].max);
    if (report && out[i] != b[i]) report->push_back({paramInfo()[i].name, b[i], out[i]});
  }
  return out;
}

Behavior BehaviorSchema::fromPreset(const YamlNode& preset, const Behavior& base,
                                    std::vector<ClampReport>* report) const {
  Behavior b = base;
  if (!preset.isMap()) preset.fail("a behavior preset is a map of parameter: value");
  for (const auto& key : preset.keys()) {
    const int i = paramIndex(key);
    if (i < 0) {
      std::string known;
      for (const auto& p : paramInfo()) known += (known.empty() ? "" : ", ") + std::string(p.name);
      throw InputError(preset.file(), preset[key].line(),
                       "unknown behavior parameter '" + key + "' (known: " + known + ")");
    }
    b[i] = preset[key].asDouble();
  }
  return clamp(b, report);
}

Behavior BehaviorSchema::loadPreset(const std::string& file,
                                    std::vector<ClampReport>* report) const {
  const YamlNode y = YamlNode::loadFile(file);
  return fromPreset(y.has("behavior") && y.isMap() && y.keys().size() == 1 ? y["behavior"] : y,
                    defaults(), report);
}

std::string BehaviorSchema::toPresetYaml(const Behavior& b) const {
  std::ostringstream o;
  o.precision(10);
  for (int i = 0; i < kBehaviorSize; ++i) {
    o << paramInfo()[i].name << ": " << b[i];
    if (*paramInfo()[i].unit) o << "  # " << paramInfo()[i].unit;
    o << "\n";
  }
  return o.str();
}

double BehaviorSchema::normalize(int i, double v) const {
  const double span = limits_[i].max - limits_[i].min;
  return span > 0.0 ? (v - limits_[i].min) / span : 0.0;
}

}  // namespace ebba::control
