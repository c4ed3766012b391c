// Features: names and units in thesis order, and the evaluation-cycle filter of thesis 4.3
// (means, but the maximum for obstacle_height; NaN samples skipped).
#include <gtest/gtest.h>

#include <cmath>

#include "adaptation/features.h"

namespace ebba::adaptation {
namespace {

TEST(Features, NamesAndUnitsInThesisOrder) {
  EXPECT_EQ(contextIndex("slope_x"), 0);
  EXPECT_EQ(contextIndex("roughness"), 3);
  EXPECT_EQ(performanceIndex("velocity_x"), 0);
  EXPECT_EQ(performanceIndex("vibration"), 9);
  EXPECT_EQ(performanceIndex("speed"), -1);
  EXPECT_STREQ(contextInfo()[0].unit, "deg");
  EXPECT_STREQ(performanceInfo()[int(PerformanceFeature::velocity_rot)].unit, "deg/s");
  EXPECT_STREQ(performanceInfo()[int(PerformanceFeature::dsa)].unit, "deg");
  EXPECT_EQ(labelWithUnit("t_cycle", "s"), "t_cycle [s]");
  EXPECT_EQ(labelWithUnit("phase_shift", ""), "phase_shift");
}

TEST(Features, CycleFilterTakesMeansAndTheMaxObstacleHeight) {
  CycleFilter f;
  f.addContext({2.0, -1.0, 0.05, 10.0});
  f.addContext({4.0, -3.0, 0.30, 20.0});
  f.addContext({6.0, std::nan(""), 0.10, 30.0});
  Performance p{};
  p.fill(1.0);
  f.addPerformance(p);
  p.fill(3.0);
  f.addPerformance(p);
  const Context z = f.context();
  EXPECT_DOUBLE_EQ(z[0], 4.0);
  EXPECT_DOUBLE_EQ(z[1], -2.0);  // the NaN sample is skipped
  EXPECT_DOUBLE_EQ(z[2], 0.30);  // maximum
  EXPECT_DOUBLE_EQ(z[3], 20.0);
  for (double v : f.performance()) EXPECT_DOUBLE_EQ(v, 2.0);
  EXPECT_EQ(f.contextSamples(), 3u);
  f.reset();
  EXPECT_TRUE(std::isnan(f.context()[0]));  // no samples: not measured
  EXPECT_EQ(f.performanceSamples(), 0u);
}

}  // namespace
}  // namespace ebba::adaptation
