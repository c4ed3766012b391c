#include "app/station/record_schedule.h"

#include <cmath>
#include <filesystem>

#include "core/input_error.h"
#include "core/units.h"
#include "core/yaml_reader.h"

namespace ebba::app {

namespace {

control::VelocityCommand readVelocity(const YamlNode& n) {
  const auto v = n.asDoubles(3);
  return {v[0], v[1], deg2rad(v[2])};
}

}  // namespace

RecordSchedule RecordSchedule::load(const std::string& file,
                                    const control::BehaviorSchema& schema) {
  const YamlNode y = YamlNode::loadFile(file);
  y.requireKnownKeys({"drive", "velocity", "max_velocity", "duration_s", "changes"});
  RecordSchedule s;
  const std::string drive = y.get("drive", "follow-path");
  if (drive != "follow-path" && drive != "velocity") {
    y["drive"].fail("expected follow-path or velocity, got '" + drive + "'");
  }
  s.follow_path = drive == "follow-path";
  if (y.has("velocity")) s.velocity = readVelocity(y["velocity"]);
  if (!s.follow_path && !y.has("velocity"))
    y.fail("drive: velocity needs a velocity: [vx, vy, vrot]");
  s.max_velocity = y.get("max_velocity", s.max_velocity);
  s.duration_s = y.get("duration_s", s.duration_s);
  // A day of simulated recording at most: a typo like 1e12 would otherwise run "forever".
  if (!(s.duration_s > 0.0) || s.duration_s > 86400.0) {
    y["duration_s"].fail("must be in (0, 86400] s");
  }
  if (!(s.max_velocity > 0.0) || s.max_velocity > 1.0) {
    y["max_velocity"].fail("must be in (0, 1] m/s");
  }
  if (y.has("changes")) {
    const YamlNode list = y["changes"];
    if (!list.isSequence()) list.fail("expected a list of changes");
    const std::string dir = std::filesystem::path(file).parent_path().string();
    for (size_t i = 0; i < list.size(); ++i) {
      const YamlNode c = list.at(i);
      c.requireKnownKeys({"at_s", "at_path_m", "behavior", "preset", "velocity"});
      ScheduledChange ch;
      if (c.has("at_s")) ch.at_s = c["at_s"].asDouble();
      if (c.has("at_path_m")) ch.at_path_m = c["at_path_m"].asDouble();
      if (ch.at_s.has_value() == ch.at_path_m.has_value()) {
        c.fail("a change needs exactly one of at_s and at_path_m");
      }
      if (c.has("preset")) {
        std::string p = c["preset"].asString();
        if (!std::filesystem::path(p).is_absolute()) p = (std::filesystem::path(dir) / p).string();
        const YamlNode preset = YamlNode::loadFile(p);
        for (const auto& k : preset.keys()) {
          const int idx = control::paramIndex(k);
          if (idx < 0)
            throw InputError(p, preset[k].line(), "unknown behavior parameter '" + k + "'");
          ch.parameters.push_back({idx, preset[k].asDouble()});
        }
      }
      if (c.has("behavior")) {
        const YamlNode b = c["behavior"];
        if (!b.isMap()) b.fail("expected a map of parameter: value");
        for (const auto& k : b.keys()) {
          const int idx = control::paramIndex(k);
          if (idx < 0) {
            throw InputError(file, b[k].line(), "unknown behavior parameter '" + k + "'");
          }
          ch.parameters.push_back({idx, b[k].asDouble()});
        }
      }
      if (c.has("velocity")) ch.velocity = readVelocity(c["velocity"]);
      s.changes.push_back(ch);
    }
  }
  (void)schema;
  return s;
}

std::vector<control::ClampReport> RecordSchedule::applyDue(Station& station, control::Behavior& b) {
  std::vector<control::ClampReport> clamped;
  const double s = station.follower().project(station.status().base.position.head<2>()).s;
  for (auto& ch : changes) {
    if (ch.applied) continue;
    if ((ch.at_s && station.time() + 1e-9 >= *ch.at_s) || (ch.at_path_m && s >= *ch.at_path_m)) {
      ch.applied = true;
      for (const auto& [i, v] : ch.parameters) b[i] = v;
      for (const auto& c : station.setBehavior(b)) clamped.push_back(c);
      if (ch.velocity) station.setVelocity(*ch.velocity);
    }
  }
  return clamped;
}

}  // namespace ebba::app
