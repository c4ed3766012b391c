#include "app/station/velocity_profile.h"

#include <cmath>

#include "core/input_error.h"
#include "core/units.h"
#include "core/yaml_reader.h"

namespace ebba::app {

VelocityProfile VelocityProfile::load(const std::string& file) {
  const YamlNode y = YamlNode::loadFile(file);
  y.requireKnownKeys({"steps", "correction_m", "heading_correction", "duration_s"});
  VelocityProfile p;
  p.correction_m = y.get("correction_m", p.correction_m);
  // Eq. 7.1 divides by the correction distance.
  if (!(p.correction_m > 0.0) || p.correction_m > 1000.0)
    y["correction_m"].fail("must be in (0, 1000] m");
  p.correct = y.get("heading_correction", p.correct);
  const YamlNode s = y["steps"];
  if (!s.isSequence() || s.size() == 0) s.fail("expected a non-empty list of steps");
  for (size_t i = 0; i < s.size(); ++i) {
    const YamlNode e = s.at(i);
    e.requireKnownKeys({"at_s", "velocity"});
    const auto v = e["velocity"].asDoubles(3);
    const double at = e["at_s"].asDouble();
    if (!(at >= 0.0) || at > 86400.0) e["at_s"].fail("must be in [0, 86400] s");
    if (!(std::fabs(v[0]) <= 1.0) || !(std::fabs(v[1]) <= 1.0) || !(std::fabs(v[2]) <= 180.0))
      e["velocity"].fail("|vx|, |vy| must be at most 1 m/s and |vrot| at most 180 deg/s");
    p.steps.push_back({at, {v[0], v[1], deg2rad(v[2])}});
    if (i > 0 && p.steps[i].at_s <= p.steps[i - 1].at_s) e["at_s"].fail("times must increase");
  }
  p.duration_s = y.get("duration_s", p.steps.back().at_s + 10.0);
  if (!(p.duration_s > p.steps.back().at_s) || p.duration_s > 86400.0)
    y["duration_s"].fail("must be after the last step's at_s and at most 86400 s");
  return p;
}

void ProfileDriver::closeStep(const Station& station, size_t i) {
  const double dt = station.time() - step_start_t_;
  if (i == 0 || dt <= 0.0) return;
  report_.push_back({{"at_s", profile_.steps[i - 1].at_s},
                     {"commanded_vx", profile_.steps[i - 1].v.vx},
                     {"actual_vx", (station.status().base.position.x() - step_start_x_) / dt}});
  step_start_t_ = station.time();
  step_start_x_ = station.status().base.position.x();
}

void ProfileDriver::update(Station& station) {
  const auto& steps = profile_.steps;
  while (next_ < steps.size() && station.time() >= steps[next_].at_s) {
    closeStep(station, next_);
    ++next_;
  }
  if (next_ == 0) return;
  control::VelocityCommand v = steps[next_ - 1].v;
  if (profile_.correct) {
    // Eq. 7.1: turn toward the x axis, c_x ahead, within the step's command interval.
    const auto& b = station.status().base;
    const double tCmd = next_ < steps.size() ? steps[next_].at_s - steps[next_ - 1].at_s : 10.0;
    v.vrot = -(std::atan2(b.position.y(), profile_.correction_m) + b.rpy().z()) / tCmd;
    v.vrot = deg2rad(std::round(rad2deg(v.vrot)));
  }
  const auto& c = station.status().command;
  if (c.vx != v.vx || c.vy != v.vy || c.vrot != v.vrot) station.setVelocity(v);
}

nlohmann::json ProfileDriver::report(const Station& station) {
  closeStep(station, next_);
  return report_;
}

}  // namespace ebba::app
