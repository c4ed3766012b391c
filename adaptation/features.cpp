#include "adaptation/features.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ebba::adaptation {

const std::array<FeatureInfo, kContextSize>& contextInfo() {
  static const std::array<FeatureInfo, kContextSize> info = {{
      {"slope_x", "deg", "slope in longitudinal direction (least-squares plane of the ROI)",
       CycleReduction::Mean},
      {"slope_y", "deg", "slope in lateral direction (least-squares plane of the ROI)",
       CycleReduction::Mean},
      {"obstacle_height", "m", "peak height difference in the ROI (Algorithm 1)",
       CycleReduction::Max},
      {"roughness", "%",
       "standard deviation of ROI heights to the least-squares plane, in percent of the "
       "robot's maximum step height",
       CycleReduction::Mean},
  }};
  return info;
}

const std::array<FeatureInfo, kPerformanceSize>& performanceInfo() {
  static const std::array<FeatureInfo, kPerformanceSize> info = {{
      {"velocity_x", "m/s", "longitudinal velocity (contact odometry)", CycleReduction::Mean},
      {"velocity_y", "m/s", "lateral velocity (contact odometry)", CycleReduction::Mean},
      {"velocity_rot", "deg/s", "angular velocity around the z axis", CycleReduction::Mean},
      {"body_height", "m", "z distance from LocoFrame to RobotFrame (eq. 3.12)",
       CycleReduction::Mean},
      {"body_width", "m", "greatest y distance between all feet (eq. 3.12)", CycleReduction::Mean},
      {"ssm", "m", "static stability margin", CycleReduction::Mean},
      {"dsa", "deg", "dynamic stability angle", CycleReduction::Mean},
      {"power", "W", "power consumption of all joints and electronics", CycleReduction::Mean},
      {"epd", "Wh/m", "energy per distance (eq. 3.15)", CycleReduction::Mean},
      {"vibration", "rad^2/s^2",
       "undesired body vibration: squared angular velocity error around x and y (eq. 3.16)",
       CycleReduction::Mean},
  }};
  return info;
}

namespace {
template <std::size_t N>
int indexOf(const std::array<FeatureInfo, N>& info, const std::string& name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (name == info[i].name) return static_cast<int>(i);
  }
  return -1;
}
}  // namespace

int contextIndex(const std::string& name) {
  return indexOf(contextInfo(), name);
}
int performanceIndex(const std::string& name) {
  return indexOf(performanceInfo(), name);
}

std::string labelWithUnit(const char* name, const char* unit) {
  std::string s = name;
  if (unit && *unit) s += std::string(" [") + unit + "]";
  return s;
}

void CycleFilter::Acc::add(double v) {
  if (!std::isfinite(v)) return;
  sum += v;
  max = n == 0 ? v : std::max(max, v);
  ++n;
}

double CycleFilter::Acc::value(CycleReduction r) const {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return r == CycleReduction::Max ? max : sum / static_cast<double>(n);
}

void CycleFilter::addContext(const Context& z) {
  for (int i = 0; i < kContextSize; ++i) z_[i].add(z[i]);
  ++z_samples_;
}

void CycleFilter::addPerformance(const Performance& p) {
  for (int i = 0; i < kPerformanceSize; ++i) p_[i].add(p[i]);
  ++p_samples_;
}

Context CycleFilter::context() const {
  Context z{};
  for (int i = 0; i < kContextSize; ++i) z[i] = z_[i].value(contextInfo()[i].reduction);
  return z;
}

Performance CycleFilter::performance() const {
  Performance p{};
  for (int i = 0; i < kPerformanceSize; ++i) p[i] = p_[i].value(performanceInfo()[i].reduction);
  return p;
}

void CycleFilter::reset() {
  *this = CycleFilter();
}

}  // namespace ebba::adaptation
