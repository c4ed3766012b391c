// RecordSchedule: a scripted operator for `ebba record` (and tests): how to drive (follow the
// path or a velocity) and which behavior changes to make at simulated times or path positions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "app/station/station.h"
#include "control/behavior.h"
#include "control/velocity_helper.h"

namespace ebba::app {

struct ScheduledChange {
  std::optional<double> at_s;       // simulated time (s)
  std::optional<double> at_path_m;  // path arc length reached (m)
  // Parameters to set (index, value); the others stay as they are.
  std::vector<std::pair<int, double>> parameters;
  std::optional<control::VelocityCommand> velocity;  // new velocity command (drive: velocity)
  bool applied = false;
};

struct RecordSchedule {
  bool follow_path = true;
  control::VelocityCommand velocity;  // drive: velocity (vrot in rad/s)
  double max_velocity = 0.1;          // follow-path
  double duration_s = 600.0;          // upper bound; a follow-path run ends with the path
  std::vector<ScheduledChange> changes;

  // Throws InputError naming the file, line and field.
  static RecordSchedule load(const std::string& file, const control::BehaviorSchema& schema);

  // Makes the changes that are due (by time or path position) on the operator's behavior `b`
  // and the Station, once each; returns what had to be clamped to the limits.
  std::vector<control::ClampReport> applyDue(Station& station, control::Behavior& b);
};

}  // namespace ebba::app
