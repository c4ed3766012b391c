// The efficiency score discriminates (thesis 5.3.1 with the calibrated power model of eq. 3.14):
// the hexapod's default tripod on flat ground spends SpaceClimber's standard 0.7 - 1.4 Wh/m,
// and a fast and a cautious behavior differ in efficiency by at least 20 points.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "core/resources.h"

using namespace ebba;
using namespace ebba::app;

namespace {

struct Walked {
  RunScores scores;
  double x = 0.0;
  int falls = 0;
};

// Walks the flat track straight ahead from standing (its first 4 m leg) with a behavior preset
// ("" for the defaults), scored as a run.
Walked walkScored(const std::string& preset, double vx, double seconds) {
  Station st(loadScenario("hexapod", "flat"));
  control::Behavior b = st.controller().schema().defaults();
  if (!preset.empty()) {
    b = st.controller().schema().loadPreset(resourceRoot() + "/behaviors/" + preset);
  }
  st.controller().setBehaviorImmediately(b);
  st.setBehavior(b);
  st.setVelocity({vx, 0.0, 0.0});
  RunScorer scorer(st);
  const long long steps = std::llround(seconds / 0.001);
  for (long long i = 0; i < steps; ++i) {
    EXPECT_TRUE(st.step());
    if (i % st.controlEvery() == 0) scorer.sample(st);
  }
  return {scorer.scores(), st.status().base.position.x(), st.status().falls};
}

}  // namespace

TEST(Efficiency, DefaultTripodSpendsSpaceClimbersEnergyPerMetre) {
  const Walked w = walkScored("", 0.1, 25.0);
  EXPECT_EQ(w.falls, 0);
  EXPECT_GT(w.x, 2.0);
  EXPECT_GE(w.scores.wh_per_m, 0.7);
  EXPECT_LE(w.scores.wh_per_m, 1.4);
  EXPECT_LT(w.scores.efficiency, 100.0);
  // The thesis' power scale (150 - 300 W for walking).
  EXPECT_GT(w.scores.mean_power_w, 150.0);
  EXPECT_LT(w.scores.mean_power_w, 350.0);
}

TEST(Efficiency, FastAndCautiousBehaviorsDifferByTwentyPoints) {
  const Walked fast = walkScored("hexapod_fast.yaml", 0.15, 25.0);
  const Walked cautious = walkScored("hexapod_cautious.yaml", 0.05, 25.0);
  EXPECT_EQ(fast.falls, 0);
  EXPECT_EQ(cautious.falls, 0);
  EXPECT_GT(fast.x, 3.0);
  EXPECT_GT(cautious.x, 1.0);
  // Slow walking pays the electronics and the posture for longer per metre (thesis 7.2).
  EXPECT_GT(cautious.scores.wh_per_m, fast.scores.wh_per_m);
  EXPECT_GE(fast.scores.efficiency - cautious.scores.efficiency, 20.0)
      << "fast " << fast.scores.wh_per_m << " Wh/m, cautious " << cautious.scores.wh_per_m
      << " Wh/m";
  EXPECT_LT(cautious.scores.efficiency, 100.0);
}
