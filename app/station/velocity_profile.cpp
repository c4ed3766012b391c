#include "app/station/velocity_profile.h"

#include <cmath>

#include "adaptation/features.h"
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

ProfileDriver::ProfileDriver(const VelocityProfile& profile, const Station& station)
    : profile_(profile),
      step_start_t_(station.time()),
      step_start_x_(station.status().base.position.x()),
      last_t_(station.time()),
      theoretical_(station.status().base.position.head<2>()) {}

void ProfileDriver::experience(const adaptation::Experience& e) {
  using F = adaptation::PerformanceFeature;
  const double epd = e.p[static_cast<int>(F::epd)], vib = e.p[static_cast<int>(F::vibration)];
  if (!std::isfinite(epd) || !std::isfinite(vib)) return;
  epd_ += epd;
  vibration_ += vib;
  ++cycles_;
}

void ProfileDriver::closeStep(const Station& station, size_t i) {
  const double dt = station.time() - step_start_t_;
  if (i == 0 || dt <= 0.0) return;
  const Eigen::Vector2d p = station.status().base.position.head<2>();
  nlohmann::json behavior;
  const control::Behavior& b = station.controller().appliedBehavior();
  for (int k = 0; k < control::kBehaviorSize; ++k) behavior[control::paramInfo()[k].name] = b[k];
  const nlohmann::json none;  // null: no cycle was evaluated in the step
  report_.push_back({{"at_s", profile_.steps[i - 1].at_s},
                     {"commanded_vx", profile_.steps[i - 1].v.vx},
                     {"actual_vx", (p.x() - step_start_x_) / dt},
                     {"position_error_m", (p - theoretical_).norm()},
                     {"cycles", cycles_},
                     {"mean_epd", cycles_ ? nlohmann::json(epd_ / cycles_) : none},
                     {"mean_vibration", cycles_ ? nlohmann::json(vibration_ / cycles_) : none},
                     {"behavior", behavior}});
  step_start_t_ = station.time();
  step_start_x_ = p.x();
  epd_ = vibration_ = 0.0;
  cycles_ = 0;
}

void ProfileDriver::update(Station& station) {
  const auto& steps = profile_.steps;
  // The theoretical position advances with the command in force since the last call.
  const double now = station.time();
  if (next_ > 0) theoretical_.x() += steps[next_ - 1].v.vx * (now - last_t_);
  last_t_ = now;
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
  if (next_ > 0) theoretical_.x() += profile_.steps[next_ - 1].v.vx * (station.time() - last_t_);
  last_t_ = station.time();
  closeStep(station, next_);
  return report_;
}

}  // namespace ebba::app
