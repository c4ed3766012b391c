// The state context features z (Z = 4, thesis 3.5) and behavior performance features p (A = 10,
// thesis 3.4) with names, storage units and descriptions, and the evaluation-cycle filter of
// thesis 4.3 that reduces the samples of one cycle to one representative value per feature.
#pragma once

#include <array>
#include <cstddef>
#include <string>

namespace ebba::adaptation {

// Storage and display units (knowledge bases, CSV, panels): angles in degrees (slope_x, slope_y,
// velocity_rot in deg/s, dsa), because the thesis' normalization limits (Table 5.1) and plots
// use degrees; roughness in percent of the robot's maximum step height (Table 5.1: 0-100 %);
// everything else SI (m, m/s, W) plus Wh/m for epd (Table 5.1) and (rad/s)^2 for vibration
// (eq. 3.16: squared norm of the angular velocity error; Table 5.1 prints its unit as g/s).
constexpr int kContextSize = 4;
constexpr int kPerformanceSize = 10;

enum class ContextFeature : int { slope_x, slope_y, obstacle_height, roughness };

enum class PerformanceFeature : int {
  velocity_x,
  velocity_y,
  velocity_rot,
  body_height,
  body_width,
  ssm,
  dsa,
  power,
  epd,
  vibration,
};

using Context = std::array<double, kContextSize>;
using Performance = std::array<double, kPerformanceSize>;

// How the samples of one evaluation cycle become the experience's value (thesis 4.3: "the mean
// is used for the estimated slope and the maximum value for the obstacle height").
enum class CycleReduction { Mean, Max };

struct FeatureInfo {
  const char* name;
  const char* unit;
  const char* description;
  CycleReduction reduction;
};

// Thesis order (eq. 3.17 for z; eqs. 3.11-3.14 for p); this order is used everywhere.
const std::array<FeatureInfo, kContextSize>& contextInfo();
const std::array<FeatureInfo, kPerformanceSize>& performanceInfo();
// -1 if the name is not a feature.
int contextIndex(const std::string& name);
int performanceIndex(const std::string& name);
// "name [unit]", or "name" for a dimensionless quantity: the CSV header and table label.
std::string labelWithUnit(const char* name, const char* unit);

// Reduces the samples of one evaluation cycle (thesis 4.3, the "filter task"): per feature the
// mean or the maximum of its finite samples; a feature without a finite sample is NaN. The
// performance features are all means: the thesis characterizes a cycle by "averaged values over
// an entire step cycle" (6.3); for the context, slopes and roughness are means and
// obstacle_height the maximum, so one tall obstacle in the cycle is not averaged away.
class CycleFilter {
 public:
  void addContext(const Context& z);
  void addPerformance(const Performance& p);
  Context context() const;
  Performance performance() const;
  std::size_t contextSamples() const { return z_samples_; }
  std::size_t performanceSamples() const { return p_samples_; }
  void reset();

 private:
  struct Acc {
    double sum = 0.0, max = 0.0;
    std::size_t n = 0;
    void add(double v);
    double value(CycleReduction r) const;
  };
  std::array<Acc, kContextSize> z_{};
  std::array<Acc, kPerformanceSize> p_{};
  std::size_t z_samples_ = 0, p_samples_ = 0;
};

}  // namespace ebba::adaptation
