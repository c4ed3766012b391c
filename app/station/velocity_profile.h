// VelocityProfile: commanded velocity steps over time (thesis 7.1) with the heading correction
// of eq. 7.1 toward the x axis, and the per-step report of what the robot achieved. Read from
// YAML: steps: [{at_s, velocity: [vx, vy, vrot_deg_s]}], correction_m (c_x),
// heading_correction, duration_s.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/station/station.h"
#include "control/velocity_helper.h"

namespace ebba::app {

struct ProfileStep {
  double at_s = 0.0;
  control::VelocityCommand v;  // vrot in rad/s
};

struct VelocityProfile {
  std::vector<ProfileStep> steps;
  double correction_m = 10.0;  // c_x of eq. 7.1
  bool correct = true;
  double duration_s = 0.0;

  // Throws InputError naming the file, line and field.
  static VelocityProfile load(const std::string& file);
};

// Follows a profile on a Station: call update() before every control period and experience()
// for every evaluated step cycle.
class ProfileDriver {
 public:
  ProfileDriver(const VelocityProfile& profile, const Station& station);
  void update(Station& station);
  void experience(const adaptation::Experience& e);
  // Closes the last step. Per step (command interval, thesis 7.1): the commanded and achieved
  // forward velocity; the distance between the robot and the theoretical position (the
  // commanded velocity integrated along the world x axis from the start, whose end the thesis
  // calls the ideal end point) at the step's end; the mean epd and vibration of the cycles
  // evaluated in it (null if none); and the behavior applied at its end (fig 7.4).
  nlohmann::json report(const Station& station);

 private:
  void closeStep(const Station& station, size_t i);

  VelocityProfile profile_;
  size_t next_ = 0;
  double step_start_t_ = 0.0, step_start_x_ = 0.0;
  double last_t_ = 0.0;
  Eigen::Vector2d theoretical_ = Eigen::Vector2d::Zero();
  double epd_ = 0.0, vibration_ = 0.0;
  int cycles_ = 0;
  nlohmann::json report_ = nlohmann::json::array();
};

}  // namespace ebba::app
