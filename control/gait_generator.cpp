#include "control/gait_generator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ebba::control {

GaitGenerator::GaitGenerator(int legs) : legs_(legs) {
  if (legs < 1) throw std::invalid_argument("GaitGenerator: at least one leg");
}

double maxSwingTime(double phase_shift, int legs) {
  const double phi = std::clamp(phase_shift, 0.0, 1.0);
  return 0.5 - phi * (0.5 - 1.0 / std::max(2, legs));
}

double GaitGenerator::maxSwing(double phase_shift) const {
  return maxSwingTime(phase_shift, legs_);
}

std::vector<double> GaitGenerator::offsets(double phase_shift) const {
  const double phi = std::clamp(phase_shift, 0.0, 1.0);
  std::vector<double> o(legs_, 0.0);
  const int single = legs_ % 2;  // an unpaired front limb
  if (single) o[0] = 0.0;
  for (int l = single; l < legs_; ++l) {
    const int pair = (l - single) / 2;
    const int side = (l - single) % 2;    // 0 left, 1 right
    const int group = (pair + side) % 2;  // diagonal group: fl, mr, rl | fr, ml, rr
    const int rank = pair + single;       // order within the group, front to rear
    double v = 0.5 * group + phi * rank / legs_;
    o[l] = v - std::floor(v);
  }
  return o;
}

}  // namespace ebba::control
