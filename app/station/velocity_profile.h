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

// Follows a profile on a Station: call before every control period.
class ProfileDriver {
 public:
  ProfileDriver(const VelocityProfile& profile, const Station& station)
      : profile_(profile),
        step_start_t_(station.time()),
        step_start_x_(station.status().base.position.x()) {}
  void update(Station& station);
  // Closes the last step; the commanded and achieved forward velocity of each step.
  nlohmann::json report(const Station& station);

 private:
  void closeStep(const Station& station, size_t i);

  VelocityProfile profile_;
  size_t next_ = 0;
  double step_start_t_ = 0.0, step_start_x_ = 0.0;
  nlohmann::json report_ = nlohmann::json::array();
};

}  // namespace ebba::app
