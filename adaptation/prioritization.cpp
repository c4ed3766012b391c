#include "adaptation/prioritization.h"

#include <cmath>
#include <filesystem>

#include "core/input_error.h"
#include "core/resources.h"
#include "core/text.h"

namespace ebba::adaptation {

namespace {

using PF = PerformanceFeature;

void set(Performance& w, PF f, double v) {
  w[static_cast<int>(f)] = v;
}

// Table 5.2.
Prioritization pathFollowing() {
  Prioritization p;
  p.name = "path_following";
  p.w.fill(0.0);
  set(p.w, PF::velocity_x, 0.8);
  set(p.w, PF::velocity_y, 0.2);
  set(p.w, PF::velocity_rot, 1.0);
  set(p.w, PF::ssm, 0.1);
  set(p.w, PF::epd, 0.1);
  set(p.w, PF::vibration, 0.1);
  return p;
}

double readWeight(const YamlNode& n) {
  if (!n.isScalar()) n.fail("expected a weight (a number >= 0)");
  const double v = n.asDouble();
  if (!std::isfinite(v) || v < 0.0) n.fail("a weight must be finite and >= 0");
  return v;
}

}  // namespace

const std::vector<std::string>& Prioritization::presetNames() {
  static const std::vector<std::string> names = {"path_following", "efficiency", "stability",
                                                 "vibration",      "accuracy",   "scores"};
  return names;
}

Prioritization Prioritization::preset(const std::string& name) {
  Prioritization p = pathFollowing();
  if (name == "path_following") return p;
  p.name = name;
  if (name == "efficiency") {
    set(p.w, PF::epd, 1.0);
  } else if (name == "stability") {
    set(p.w, PF::ssm, 1.0);
  } else if (name == "vibration") {
    set(p.w, PF::vibration, 1.0);
  } else if (name == "accuracy") {
    set(p.w, PF::ssm, 0.0);
    set(p.w, PF::epd, 0.0);
    set(p.w, PF::vibration, 0.0);
  } else if (name == "scores") {
    // The features behind the run's scores (5.3.1): the velocities behind position accuracy as
    // in Table 5.2, and dsa (stability) and epd (efficiency) weighed as much as velocity_x.
    set(p.w, PF::dsa, 1.0);
    set(p.w, PF::epd, 1.0);
  } else {
    throw InputError("unknown prioritization preset '" + name +
                     "' (presets: " + joinText(presetNames()) + ")");
  }
  return p;
}

Prioritization Prioritization::fromYaml(const YamlNode& root) {
  if (!root.isMap()) root.fail("expected a map of performance feature names to weights");
  std::vector<std::string> allowed = {"base", "context"};
  for (const auto& f : performanceInfo()) allowed.push_back(f.name);
  root.requireKnownKeys(allowed);
  Prioritization p;
  p.w.fill(0.0);
  if (root.has("base")) {
    const YamlNode b = root["base"];
    try {
      p = preset(b.asString());
    } catch (const InputError& e) {
      b.fail(e.reason());
    }
  }
  p.name = root.file();
  for (int i = 0; i < kPerformanceSize; ++i) {
    const char* n = performanceInfo()[i].name;
    if (root.has(n)) p.w[i] = readWeight(root[n]);
  }
  if (root.has("context")) {
    const YamlNode c = root["context"];
    if (!c.isMap()) c.fail("expected a map of state context feature names to weights");
    std::vector<std::string> names;
    for (const auto& f : contextInfo()) names.push_back(f.name);
    c.requireKnownKeys(names);
    for (int f = 0; f < kContextSize; ++f) {
      if (c.has(names[f])) p.w_z[f] = readWeight(c[names[f]]);
    }
  }
  double sw = 0.0, sz = 0.0;
  for (double v : p.w) sw += v;
  for (double v : p.w_z) sz += v;
  if (!(sw > 0.0)) root.fail("at least one performance weight must be > 0");
  if (!(sz > 0.0)) root.fail("at least one context weight must be > 0");
  return p;
}

Prioritization Prioritization::loadFile(const std::string& file) {
  return fromYaml(YamlNode::loadFile(file));
}

Prioritization Prioritization::presetOrFile(const std::string& name_or_file) {
  for (const auto& n : presetNames()) {
    if (n == name_or_file) return preset(n);
  }
  if (!pathExists(name_or_file)) {
    throw InputError("prioritization '" + name_or_file + "' is neither a preset (" +
                     joinText(presetNames()) + ") nor an existing YAML file");
  }
  return loadFile(name_or_file);
}

void Prioritization::validate() const {
  double sw = 0.0, sz = 0.0;
  for (int i = 0; i < kPerformanceSize; ++i) {
    if (!std::isfinite(w[i]) || w[i] < 0.0) {
      throw InputError(
          name, 0,
          std::string("weight of ") + performanceInfo()[i].name + " must be finite and >= 0");
    }
    sw += w[i];
  }
  for (int f = 0; f < kContextSize; ++f) {
    if (!std::isfinite(w_z[f]) || w_z[f] < 0.0) {
      throw InputError(
          name, 0,
          std::string("context weight of ") + contextInfo()[f].name + " must be finite and >= 0");
    }
    sz += w_z[f];
  }
  if (!(sw > 0.0)) throw InputError(name, 0, "at least one performance weight must be > 0");
  if (!(sz > 0.0)) throw InputError(name, 0, "at least one context weight must be > 0");
}

}  // namespace ebba::adaptation
