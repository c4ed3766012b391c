#include "control/controller_file.h"

#include <cstdio>

#include "core/resources.h"

namespace ebba::control {

namespace {
std::string rangeText(OptionRange r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "must be a number from %g to %g", r.lo, r.hi);
  return buf;
}
}  // namespace

void applyControllerYaml(const YamlNode& map, ControllerOptions& out) {
  if (!map.isMap()) {
    map.fail(
        "expected a map of the controller's options (edr_inhibition, lift_guard_s, "
        "lift_guard_margin, attitude_gain, gravity_com_rate)");
  }
  map.requireKnownKeys(
      {"edr_inhibition", "lift_guard_s", "lift_guard_margin", "attitude_gain", "gravity_com_rate"});
  ControllerOptions o = out;  // all or nothing: `out` changes only when every key is good
  if (map.has("edr_inhibition")) {
    const YamlNode n = map["edr_inhibition"];
    const std::string rule = n.asString();
    if (!parseEdrInhibition(rule, &o.edr_inhibition))
      n.fail("must be axes or corner, got '" + rule + "'");
  }
  const struct {
    const char* key;
    OptionRange range;
    double* value;
  } numbers[] = {{"lift_guard_s", kLiftGuardRange, &o.lift_guard_s},
                 {"lift_guard_margin", kLiftGuardMarginRange, &o.lift_guard_margin},
                 {"attitude_gain", kAttitudeGainRange, &o.attitude_gain},
                 {"gravity_com_rate", kGravityComRateRange, &o.gravity_com_rate}};
  for (const auto& n : numbers) {
    if (!map.has(n.key)) continue;
    const YamlNode v = map[n.key];
    const double x = v.asDouble();  // names the field when it is not a number
    if (!(x >= n.range.lo && x <= n.range.hi)) v.fail(rangeText(n.range));
    *n.value = x;
  }
  out = o;
}

std::string controllerFilePath(const std::string& name) {
  if (name.empty() || pathExists(name) || name.find('/') != std::string::npos) return name;
  const std::string shipped = resourceRoot() + "/controllers/" + name;
  for (const std::string& f : {shipped, shipped + ".yaml"}) {
    if (pathExists(f)) return f;
  }
  return name;
}

void applyControllerFile(const std::string& file, ControllerOptions& o) {
  applyControllerYaml(YamlNode::loadFile(controllerFilePath(file)), o);
}

}  // namespace ebba::control
