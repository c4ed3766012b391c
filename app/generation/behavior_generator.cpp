#include "app/generation/behavior_generator.h"
#include "core/number_text.h"
#include "core/resources.h"
#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace ebba::app {

using control::Behavior;
using control::BehaviorSchema;
using control::Param;

std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::string hashHex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

std::string fmt(double v) {
  return formatDouble(v, 6);  // "%g" without the locale (LANG=de_DE would write "0,5")
}

void requireInLimits(const YamlNode& n, const BehaviorSchema& schema, int index, double v) {
  const auto& l = schema.limits(index);
  if (v < l.min - 1e-12 || v > l.max + 1e-12) {
    n.fail(std::string("value ") + fmt(v) + " of " + control::paramInfo()[index].name +
           " is outside the robot's limits [" + fmt(l.min) + ", " + fmt(l.max) + "]");
  }
}

GridParameter readParameter(const std::string& name, const YamlNode& n,
                            const BehaviorSchema& schema) {
  GridParameter g;
  g.index = control::paramIndex(name);
  g.line = n.line();
  if (g.index < 0) {
    std::string known;
    for (const auto& p : control::paramInfo())
      known += (known.empty() ? "" : ", ") + std::string(p.name);
    n.fail("unknown behavior parameter '" + name + "' (known: " + known + ")");
  }
  if (!n.isMap()) n.fail("expected {range: [min, max], values: N} or {values: [v1, v2, ...]}");
  n.requireKnownKeys({"range", "values"});
  const auto& limits = schema.limits(g.index);
  if (!n.has("values")) n.fail("missing field 'values' (a count with 'range', or a list)");
  const YamlNode values = n["values"];
  if (n.has("range")) {
    const auto r = n["range"].asDoubles(2);
    if (!(r[0] < r[1])) n["range"].fail("range [min, max] needs min < max");
    requireInLimits(n["range"], schema, g.index, r[0]);
    requireInLimits(n["range"], schema, g.index, r[1]);
    if (!values.isScalar()) values.fail("with 'range', 'values' is the number of values (>= 1)");
    const int count = values.asInt();
    if (count < 1) values.fail("the number of values must be at least 1, got " + fmt(count));
    if (count > BehaviorGenerator::kMaxValuesPerParameter) {
      values.fail("at most " + fmt(BehaviorGenerator::kMaxValuesPerParameter) +
                  " values per parameter, got " + fmt(count));
    }
    for (int k = 0; k < count; ++k) {
      g.values.push_back(count == 1 ? 0.5 * (r[0] + r[1])
                                    : r[0] + (r[1] - r[0]) * k / static_cast<double>(count - 1));
    }
    g.range = r[1] - r[0];
  } else {
    if (!values.isSequence() || values.size() == 0) {
      values.fail("without 'range', 'values' is a non-empty list of values");
    }
    if (values.size() > static_cast<size_t>(BehaviorGenerator::kMaxValuesPerParameter)) {
      values.fail("at most " + fmt(BehaviorGenerator::kMaxValuesPerParameter) +
                  " values per parameter, got " + fmt(values.size()));
    }
    g.values = values.asDoubles();
    for (size_t k = 0; k < g.values.size(); ++k) {
      requireInLimits(values.at(k), schema, g.index, g.values[k]);
      for (size_t j = 0; j < k; ++j) {
        if (g.values[j] == g.values[k]) values.at(k).fail("value " + fmt(g.values[k]) + " twice");
      }
    }
    const auto [lo, hi] = std::minmax_element(g.values.begin(), g.values.end());
    g.range = *hi - *lo;
  }
  // A single value has no span: the noise is then a share of the robot's limits.
  if (g.range <= 0.0) g.range = limits.max - limits.min;
  return g;
}

}  // namespace

BehaviorGenerator::BehaviorGenerator(BehaviorGrid grid, BehaviorSchema schema)
    : grid_(std::move(grid)), schema_(std::move(schema)) {}

BehaviorGenerator BehaviorGenerator::load(const std::string& file, const BehaviorSchema& schema) {
  return fromYaml(YamlNode::loadFile(file), schema);
}

BehaviorGenerator BehaviorGenerator::fromYaml(const YamlNode& root, const BehaviorSchema& schema) {
  if (!root.isMap()) root.fail("a behavior grid is a map (parameters, noise, base, ...)");
  root.requireKnownKeys(
      {"description", "parameters", "noise", "base", "velocity", "evaluation_s", "warmup_cycles"});
  BehaviorGrid g;
  g.file = root.file();
  g.base = schema.defaults();
  if (root.has("base")) {
    g.base_name = root["base"].asString();
    if (g.base_name != "default") {
      std::filesystem::path p(g.base_name);
      if (p.is_relative() && !root.file().empty()) {
        p = std::filesystem::path(root.file()).parent_path() / p;
      }
      if (!pathExists(p)) {
        root["base"].fail("base: no preset file '" + p.string() + "' (or write 'default')");
      }
      std::vector<control::ClampReport> report;
      g.base = schema.loadPreset(p.string(), &report);
      if (!report.empty()) {
        root["base"].fail("base preset " + p.string() + ": " + report.front().name + " = " +
                          fmt(report.front().requested) + " is outside the robot's limits");
      }
    }
  }
  const YamlNode params = root["parameters"];
  if (!params.isMap() || params.keys().empty()) {
    params.fail("'parameters' is a non-empty map of parameter name: {range, values}");
  }
  double behaviors = 1.0;
  for (const auto& name : params.keys()) {
    g.parameters.push_back(readParameter(name, params[name], schema));
    behaviors *= static_cast<double>(g.parameters.back().values.size());
    if (behaviors > static_cast<double>(BehaviorGenerator::kMaxBehaviors)) {
      params[name].fail("the grid has more than " +
                        std::to_string(BehaviorGenerator::kMaxBehaviors) +
                        " behaviors (the product of the value counts) by this parameter");
    }
  }
  g.noise = root.get("noise", 0.0);
  if (!(g.noise >= 0.0 && g.noise <= 1.0)) {
    root["noise"].fail("noise is a share of the parameter range, between 0 and 1");
  }
  if (root.has("velocity")) {
    // [vx, vy, vrot] or a list of them.
    const YamlNode vel = root["velocity"];
    std::vector<YamlNode> items;
    if (vel.isSequence() && vel.size() > 0 && vel.at(0).isSequence()) {
      for (size_t i = 0; i < vel.size(); ++i) items.push_back(vel.at(i));
    } else {
      items.push_back(vel);
    }
    for (const YamlNode& item : items) {
      const auto v = item.asDoubles(3);
      g.velocities.push_back(control::VelocityCommand{v[0], v[1], deg2rad(v[2])});
    }
    if (behaviors * static_cast<double>(g.velocities.size()) >
        static_cast<double>(BehaviorGenerator::kMaxBehaviors)) {
      vel.fail("the grid has more than " + std::to_string(BehaviorGenerator::kMaxBehaviors) +
               " behaviors (the product of the value counts times the velocities)");
    }
    for (const auto& p : g.parameters) {
      if (p.index == static_cast<int>(Param::step_length_x) ||
          p.index == static_cast<int>(Param::step_length_y) ||
          p.index == static_cast<int>(Param::turn_rate)) {
        throw InputError(g.file, p.line,
                         std::string("'") + control::paramInfo()[p.index].name +
                             "' cannot vary with 'velocity': the velocity sets the step lengths "
                             "and the turn rate (inverse of eq. 3.9)");
      }
    }
  }
  g.evaluation_s = root.get("evaluation_s", 20.0);
  if (!(g.evaluation_s > 0.0 && g.evaluation_s <= 3600.0)) {
    root["evaluation_s"].fail("evaluation_s must be in (0, 3600] seconds");
  }
  g.warmup_cycles = root.get("warmup_cycles", 1);
  if (g.warmup_cycles < 0 || g.warmup_cycles > BehaviorGenerator::kMaxWarmupCycles) {
    root["warmup_cycles"].fail("warmup_cycles must be in [0, " +
                               fmt(BehaviorGenerator::kMaxWarmupCycles) + "]");
  }
  return BehaviorGenerator(std::move(g), schema);
}

namespace {

size_t combinations(const BehaviorGrid& g) {
  size_t n = 1;
  for (const auto& p : g.parameters) n *= p.values.size();
  return n;
}

}  // namespace

size_t BehaviorGenerator::count() const {
  return combinations(grid_) * std::max<size_t>(1, grid_.velocities.size());
}

Behavior BehaviorGenerator::behavior(size_t i, std::uint64_t seed) const {
  Behavior b = grid_.base;
  // The velocity is the outermost digit; the combination of values and its noise come from the
  // index within one velocity's behaviors.
  const size_t n = combinations(grid_);
  const size_t velocity = i / n, combination = i % n;
  // Mixed radix, the last parameter fastest.
  size_t rest = combination;
  std::vector<size_t> digit(grid_.parameters.size());
  for (size_t k = grid_.parameters.size(); k-- > 0;) {
    digit[k] = rest % grid_.parameters[k].values.size();
    rest /= grid_.parameters[k].values.size();
  }
  std::uint64_t state = mixSeed(seed ^ mixSeed(static_cast<std::uint64_t>(combination) + 1));
  for (size_t k = 0; k < grid_.parameters.size(); ++k) {
    const GridParameter& p = grid_.parameters[k];
    double v = p.values[digit[k]];
    if (grid_.noise > 0.0) {
      state = mixSeed(state);
      const double u = static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
      v += grid_.noise * p.range * (2.0 * u - 1.0);
    }
    const auto& l = schema_.limits(p.index);
    b[p.index] = std::clamp(v, l.min, l.max);
  }
  if (!grid_.velocities.empty()) {
    b = control::behaviorForVelocity(b, grid_.velocities.at(velocity), schema_);
  }
  return schema_.clamp(b);
}

std::vector<Behavior> BehaviorGenerator::behaviors(std::uint64_t seed) const {
  std::vector<Behavior> out;
  out.reserve(count());
  for (size_t i = 0; i < count(); ++i) out.push_back(behavior(i, seed));
  return out;
}

}  // namespace ebba::app
