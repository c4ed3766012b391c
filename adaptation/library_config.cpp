#include "adaptation/library_config.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>

#include "adaptation/round_trip.h"
#include "core/resources.h"
#include "core/robot_description.h"

namespace ebba::adaptation {

using control::kBehaviorSize;
using control::paramInfo;

namespace {

std::vector<std::string> paramNames() {
  std::vector<std::string> v;
  for (const auto& p : paramInfo()) v.push_back(p.name);
  return v;
}

// A name used as an identifier in knowledge bases and on the command line.
void checkIdentifier(const YamlNode& n, const std::string& name) {
  if (name.empty()) n.fail("empty name");
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) n.fail("name '" + name + "' may only hold letters, digits, '_' and '-'");
  }
}

char letter(const YamlNode& n) {
  const std::string s = n.asString();
  if (s.size() != 1 || !std::isupper(static_cast<unsigned char>(s[0]))) {
    n.fail("expected one upper-case letter, not '" + s + "'");
  }
  return s[0];
}

FeatureLimits readLimits(const YamlNode& n) {
  const auto v = n.asDoubles(2);
  if (!std::isfinite(v[0]) || !std::isfinite(v[1])) n.fail("limits must be finite");
  if (!(v[0] < v[1])) n.fail("min must be less than max");
  return {v[0], v[1]};
}

template <std::size_t N>
std::array<FeatureLimits, N> readFeatureLimits(const YamlNode& section,
                                               const std::array<FeatureInfo, N>& info) {
  std::vector<std::string> names;
  for (const auto& f : info) names.push_back(f.name);
  section.requireKnownKeys(names);
  std::array<FeatureLimits, N> limits{};
  for (std::size_t i = 0; i < N; ++i) limits[i] = readLimits(section[info[i].name]);
  return limits;
}

void readTargets(const YamlNode& action, const char* key, TargetKind kind, ActionConfig* a) {
  if (!action.has(key)) return;
  const YamlNode list = action[key];
  if (!list.isSequence()) list.fail("expected a list of performance feature names");
  for (size_t i = 0; i < list.size(); ++i) {
    const YamlNode n = list.at(i);
    const std::string name = n.asString();
    const int f = performanceIndex(name);
    if (f < 0) n.fail("unknown performance feature '" + name + "'");
    if (a->targets[f] != TargetKind::None) n.fail("feature '" + name + "' listed twice");
    a->targets[f] = kind;
  }
}

// A BehaviorSchema from explicit limits, through the schema's own validating reader.
control::BehaviorSchema makeSchema(const std::array<control::ParamLimits, kBehaviorSize>& l,
                                   const std::string& file) {
  YAML::Node map(YAML::NodeType::Map);
  for (int i = 0; i < kBehaviorSize; ++i) {
    YAML::Node v(YAML::NodeType::Sequence);
    v.push_back(l[i].min);
    v.push_back(l[i].max);
    v.push_back(l[i].def);
    map[paramInfo()[i].name] = v;
  }
  return control::BehaviorSchema::fromYaml(YamlNode(map, file, "behavior"));
}

}  // namespace

const char* targetKindName(TargetKind k) {
  switch (k) {
    case TargetKind::Commanded:
      return "commanded";
    case TargetKind::Maximize:
      return "maximize";
    case TargetKind::Minimize:
      return "minimize";
    case TargetKind::None:
      break;
  }
  return "none";
}

LibraryConfig LibraryConfig::fromYaml(const YamlNode& root,
                                      const control::BehaviorSchema* robot_schema) {
  if (!root.isMap()) root.fail("expected a library configuration (a map)");
  root.requireKnownKeys({"robot", "id_prefix", "description", "setups", "motion_controllers",
                         "actions", "behavior", "context_limits", "performance_limits"});
  LibraryConfig c;
  c.robot = root["robot"].asString();
  checkIdentifier(root["robot"], c.robot);
  c.id_prefix = letter(root["id_prefix"]);
  c.description = root.get("description", "");

  const YamlNode setups = root["setups"];
  if (!setups.isMap() || setups.size() == 0) setups.fail("expected a map of setups");
  for (const auto& name : setups.keys()) {
    const YamlNode s = setups[name];
    checkIdentifier(s, name);
    s.requireKnownKeys({"code", "description"});
    c.setups.push_back({name, s.get("description", ""), letter(s["code"])});
  }

  const YamlNode mcs = root["motion_controllers"];
  if (!mcs.isMap() || mcs.size() == 0) mcs.fail("expected a map of motion controllers");
  for (const auto& name : mcs.keys()) {
    const YamlNode m = mcs[name];
    checkIdentifier(m, name);
    m.requireKnownKeys({"description"});
    c.motion_controllers.push_back({name, m.get("description", "")});
  }

  const YamlNode actions = root["actions"];
  if (!actions.isMap() || actions.size() == 0) actions.fail("expected a map of actions");
  for (const auto& name : actions.keys()) {
    const YamlNode a = actions[name];
    checkIdentifier(a, name);
    a.requireKnownKeys({"description", "motion_controllers", "commanded", "maximize", "minimize"});
    ActionConfig ac;
    ac.name = name;
    ac.description = a.get("description", "");
    const YamlNode list = a["motion_controllers"];
    if (!list.isSequence() || list.size() == 0) list.fail("expected a list of motion controllers");
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string mc = list.at(i).asString();
      if (!c.findMotionController(mc)) list.at(i).fail("unknown motion controller '" + mc + "'");
      ac.motion_controllers.push_back(mc);
    }
    readTargets(a, "commanded", TargetKind::Commanded, &ac);
    readTargets(a, "maximize", TargetKind::Maximize, &ac);
    readTargets(a, "minimize", TargetKind::Minimize, &ac);
    c.actions.push_back(ac);
  }

  // Behavior limits (thesis 4.2): exploration borders within the robot's limits.
  std::array<control::ParamLimits, kBehaviorSize> limits{};
  if (robot_schema) {
    for (int i = 0; i < kBehaviorSize; ++i) limits[i] = robot_schema->limits(i);
  }
  c.adaptable.fill(true);
  if (root.has("behavior")) {
    const YamlNode b = root["behavior"];
    b.requireKnownKeys({"adaptable", "limits", "defaults"});
    if (b.has("limits")) {
      const YamlNode l = b["limits"];
      if (!l.isMap()) l.fail("expected a map name: [min, max] or [min, max, default]");
      l.requireKnownKeys(paramNames());
      for (int i = 0; i < kBehaviorSize; ++i) {
        const char* name = paramInfo()[i].name;
        if (!l.has(name)) {
          if (!robot_schema) l.fail(std::string("missing parameter '") + name + "'");
          continue;
        }
        const YamlNode n = l[name];
        const auto v = n.asDoubles();
        if (v.size() != 2 && v.size() != 3) n.fail("expected [min, max] or [min, max, default]");
        if (!(v[0] <= v[1])) n.fail("min must not exceed max");
        if (robot_schema) {
          const auto& r = robot_schema->limits(i);
          if (v[0] < r.min || v[1] > r.max) {
            n.fail("limits [" + roundTrip(v[0]) + ", " + roundTrip(v[1]) +
                   "] exceed the robot's [" + roundTrip(r.min) + ", " + roundTrip(r.max) + "]");
          }
        } else if (v.size() != 3) {
          n.fail("a self-contained library lists [min, max, default]");
        }
        limits[i].min = v[0];
        limits[i].max = v[1];
        if (v.size() == 3) {
          limits[i].def = v[2];
        } else {
          limits[i].def = std::clamp(limits[i].def, v[0], v[1]);
        }
        if (limits[i].def < v[0] || limits[i].def > v[1]) n.fail("default outside [min, max]");
      }
    } else if (!robot_schema) {
      b.fail("missing field 'limits'");
    }
    if (b.has("defaults")) {
      const YamlNode d = b["defaults"];
      if (!d.isMap()) d.fail("expected a map name: value");
      d.requireKnownKeys(paramNames());
      for (const auto& name : d.keys()) {
        const int i = control::paramIndex(name);
        const double v = d[name].asDouble();
        if (v < limits[i].min || v > limits[i].max) {
          d[name].fail("default " + roundTrip(v) + " outside the limits [" +
                       roundTrip(limits[i].min) + ", " + roundTrip(limits[i].max) + "]");
        }
        limits[i].def = v;
      }
    }
    if (b.has("adaptable")) {
      const YamlNode a = b["adaptable"];
      if (a.isScalar()) {
        if (a.asString() != "all") a.fail("expected 'all' or a list of parameter names");
      } else {
        if (!a.isSequence()) a.fail("expected 'all' or a list of parameter names");
        c.adaptable.fill(false);
        for (size_t i = 0; i < a.size(); ++i) {
          const std::string name = a.at(i).asString();
          const int p = control::paramIndex(name);
          if (p < 0) a.at(i).fail("unknown behavior parameter '" + name + "'");
          if (c.adaptable[p]) a.at(i).fail("parameter '" + name + "' listed twice");
          c.adaptable[p] = true;
        }
      }
    }
  } else if (!robot_schema) {
    root.fail("missing field 'behavior'");
  }
  c.behavior = makeSchema(limits, root.file());

  c.context_limits = readFeatureLimits(root["context_limits"], contextInfo());
  c.performance_limits = readFeatureLimits(root["performance_limits"], performanceInfo());
  return c;
}

LibraryConfig LibraryConfig::loadString(const std::string& text, const std::string& name) {
  const YamlNode root = YamlNode::loadString(text, name);
  if (!root.isMap()) root.fail("expected a library configuration (a map)");
  const YamlNode robot = root["robot"];
  const RobotDescription desc = loadRobotDescription(resolveRobotDir(robot.asString()));
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(desc);
  return fromYaml(root, &schema);
}

LibraryConfig LibraryConfig::loadFile(const std::string& file) {
  const YamlNode root = YamlNode::loadFile(file);
  if (!root.isMap()) root.fail("expected a library configuration (a map)");
  const std::string name = root["robot"].asString();
  // A robot folder's own library.yaml names the robot of that folder.
  const std::filesystem::path folder = std::filesystem::path(file).parent_path();
  std::optional<RobotDescription> desc;
  if (pathExists(folder / "robot.yaml")) {
    RobotDescription own = loadRobotDescription(folder.empty() ? "." : folder.string());
    if (own.name == name) desc = std::move(own);
  }
  if (!desc) desc = loadRobotDescription(resolveRobotDir(name));
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(*desc);
  return fromYaml(root, &schema);
}

std::string LibraryConfig::fileFor(const std::string& robot) {
  std::string dir;
  try {
    dir = resolveRobotDir(robot);
  } catch (const InputError&) {
    // Not a robot known here: only a shipped library configuration can name it.
  }
  if (!dir.empty() && pathExists(std::filesystem::path(dir) / "library.yaml")) {
    return (std::filesystem::path(dir) / "library.yaml").string();
  }
  const std::filesystem::path p =
      std::filesystem::path(resourceRoot()) / "libraries" / (robot + ".yaml");
  if (!pathExists(p)) {
    throw InputError(p.string(), 0,
                     "no library configuration for robot '" + robot +
                         "' (neither shipped here nor a library.yaml in its robot folder" +
                         (dir.empty() ? "" : " " + dir) + "; `ebba robot init` writes one)");
  }
  return p.string();
}

LibraryConfig LibraryConfig::derivedFor(const RobotDescription& robot) {
  const std::string kind = robot.legs.size() >= 6 ? "hexapod" : "quadruped";
  const YamlNode root = YamlNode::loadFile(fileFor(kind));
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(robot);
  // The template read against this robot's schema: what it adapts, its feature limits, and
  // this robot's behavior limits and defaults.
  LibraryConfig c = fromYaml(root, &schema);
  c.robot = robot.name;
  c.id_prefix = robot.name.empty()
                    ? 'X'
                    : static_cast<char>(std::toupper(static_cast<unsigned char>(robot.name[0])));
  if (!std::isalpha(static_cast<unsigned char>(c.id_prefix))) c.id_prefix = 'X';
  c.description = "library of " + robot.name + " (derived from the " + kind +
                  "'s by ebba robot init; adjust the limits to the robot)";
  c.behavior = schema;
  // Scores and distances normalize by these limits (thesis 4.3): the body height around this
  // robot's stand height rather than the template robot's.
  auto& h = c.performance_limits[static_cast<int>(PerformanceFeature::body_height)];
  h.min = 0.6 * robot.stand_height;
  h.max = 1.3 * robot.stand_height;
  return c;
}

namespace {
std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') q += '\\';
    q += ch;
  }
  return q + "\"";
}

std::string pair(const FeatureLimits& l) {
  return "[" + roundTrip(l.min) + ", " + roundTrip(l.max) + "]";
}
}  // namespace

std::string LibraryConfig::toYaml() const {
  std::ostringstream o;
  o << "# Behavior library configuration (self-contained; see resources/libraries/README.md)\n";
  o << "robot: " << robot << "\n";
  o << "id_prefix: " << id_prefix << "\n";
  o << "description: " << quoted(description) << "\n";
  o << "setups:\n";
  for (const auto& s : setups) {
    o << "  " << s.name << ": {code: " << s.code << ", description: " << quoted(s.description)
      << "}\n";
  }
  o << "motion_controllers:\n";
  for (const auto& m : motion_controllers) {
    o << "  " << m.name << ": {description: " << quoted(m.description) << "}\n";
  }
  o << "actions:\n";
  for (const auto& a : actions) {
    o << "  " << a.name << ":\n";
    o << "    description: " << quoted(a.description) << "\n";
    o << "    motion_controllers: [";
    for (size_t i = 0; i < a.motion_controllers.size(); ++i) {
      o << (i ? ", " : "") << a.motion_controllers[i];
    }
    o << "]\n";
    for (TargetKind k : {TargetKind::Commanded, TargetKind::Maximize, TargetKind::Minimize}) {
      o << "    " << targetKindName(k) << ": [";
      bool first = true;
      for (int f = 0; f < kPerformanceSize; ++f) {
        if (a.targets[f] != k) continue;
        o << (first ? "" : ", ") << performanceInfo()[f].name;
        first = false;
      }
      o << "]\n";
    }
  }
  o << "behavior:\n";
  o << "  adaptable: [";
  bool first = true;
  for (int i = 0; i < kBehaviorSize; ++i) {
    if (!adaptable[i]) continue;
    o << (first ? "" : ", ") << paramInfo()[i].name;
    first = false;
  }
  o << "]\n";
  o << "  limits:  # [min, max, default]\n";
  for (int i = 0; i < kBehaviorSize; ++i) {
    const auto& l = behavior.limits(i);
    o << "    " << paramInfo()[i].name << ": [" << roundTrip(l.min) << ", " << roundTrip(l.max)
      << ", " << roundTrip(l.def) << "]\n";
  }
  o << "context_limits:\n";
  for (int i = 0; i < kContextSize; ++i) {
    o << "  " << contextInfo()[i].name << ": " << pair(context_limits[i]) << "\n";
  }
  o << "performance_limits:\n";
  for (int i = 0; i < kPerformanceSize; ++i) {
    o << "  " << performanceInfo()[i].name << ": " << pair(performance_limits[i]) << "\n";
  }
  return o.str();
}

const ActionConfig* LibraryConfig::findAction(const std::string& name) const {
  for (const auto& a : actions) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

const MotionControllerConfig* LibraryConfig::findMotionController(const std::string& name) const {
  for (const auto& m : motion_controllers) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const SetupConfig* LibraryConfig::findSetup(const std::string& name) const {
  for (const auto& s : setups) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

int LibraryConfig::adaptableCount() const {
  int n = 0;
  for (bool a : adaptable) n += a ? 1 : 0;
  return n;
}

Performance LibraryConfig::targetValues(const std::string& action,
                                        const Performance& commanded) const {
  const ActionConfig* a = findAction(action);
  if (!a) throw InputError("unknown action '" + action + "' in library of robot " + robot);
  Performance t{};
  for (int f = 0; f < kPerformanceSize; ++f) {
    switch (a->targets[f]) {
      case TargetKind::Commanded:
        t[f] = commanded[f];
        break;
      case TargetKind::Maximize:
        t[f] = performance_limits[f].max;
        break;
      case TargetKind::Minimize:
        t[f] = performance_limits[f].min;
        break;
      case TargetKind::None:
        t[f] = std::numeric_limits<double>::quiet_NaN();
        break;
    }
  }
  return t;
}

double LibraryConfig::normalizeContext(int i, double v) const {
  const auto& l = context_limits[i];
  return (v - l.min) / (l.max - l.min);
}

double LibraryConfig::normalizePerformance(int i, double v) const {
  const auto& l = performance_limits[i];
  return (v - l.min) / (l.max - l.min);
}

}  // namespace ebba::adaptation
