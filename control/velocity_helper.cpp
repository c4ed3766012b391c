#include "control/velocity_helper.h"

#include <algorithm>

namespace ebba::control {

double effectiveShift(const Behavior& b) {
  const double fps = std::clamp(b[Param::phase_shortage], 0.0, 0.95);
  return b[Param::t_shift] + fps * (b[Param::t_lift] + b[Param::t_down]);
}

VelocityCommand theoreticalVelocity(const Behavior& b) {
  const double denom = (1.0 - effectiveShift(b)) * b[Param::t_cycle];
  VelocityCommand v;
  if (denom <= 0.0) return v;
  v.vx = b[Param::step_length_x] / denom;
  v.vy = b[Param::step_length_y] / denom;
  v.vrot = b[Param::turn_rate] / denom;
  return v;
}

Behavior behaviorForVelocity(const Behavior& b, const VelocityCommand& cmd,
                             const BehaviorSchema& schema, std::vector<ClampReport>* report) {
  Behavior out = b;
  const double k = (1.0 - effectiveShift(b)) * b[Param::t_cycle];
  out[Param::step_length_x] = cmd.vx * k;
  out[Param::step_length_y] = cmd.vy * k;
  out[Param::turn_rate] = cmd.vrot * k;
  return schema.clamp(out, report);
}

}  // namespace ebba::control
