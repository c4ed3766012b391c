// Eq. 3.9 and its inverse: the theoretical walking velocity of a behavior, and the step lengths
// and turn rate that give a commanded velocity at the current t_cycle and t_shift.
#pragma once

#include <Eigen/Core>

#include "control/behavior.h"

namespace ebba::control {

struct VelocityCommand {
  double vx = 0.0;    // m/s, forward
  double vy = 0.0;    // m/s, left
  double vrot = 0.0;  // rad/s, counter-clockwise
};

// The portion of the cycle the foot moves forward: t_shift, prolonged by the phase shortage
// (thesis 3.3.4: phase_shortage shortens lift and down in favour of the shift).
double effectiveShift(const Behavior& b);
// Eq. 3.9: v_theo = l_step / ((1 - t_shift) t_cycle), for x, y and the turn rate.
VelocityCommand theoreticalVelocity(const Behavior& b);
// The inverse of eq. 3.9: b with step_length_x/y and turn_rate set for the command, clamped to
// the schema's limits (clamped parameters appended to `report`).
Behavior behaviorForVelocity(const Behavior& b, const VelocityCommand& cmd,
                             const BehaviorSchema& schema,
                             std::vector<ClampReport>* report = nullptr);

}  // namespace ebba::control
