// Units: the one place for angle conversions. Files and people speak degrees (tracks, behavior
// limits, velocity_rot in deg/s); the code computes in radians.
#pragma once

#include <cmath>

namespace ebba {

constexpr double kPi = 3.14159265358979323846;
constexpr double deg2rad(double deg) {
  return deg * (kPi / 180.0);
}
constexpr double rad2deg(double rad) {
  return rad * (180.0 / kPi);
}

}  // namespace ebba
