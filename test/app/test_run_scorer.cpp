// The run scores of thesis 5.3.1 (RunScorer): normalizations at and between the limits,
// completion, the failure rule, the robot's efficiency limits, idle accuracy; and the Station's
// failure handling as the scores see it (a tipped robot counts once, is set back, walks on).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "app/station/run_scorer.h"
#include "app/station/scenario.h"
#include "app/station/station.h"
#include "core/input_error.h"

using namespace ebba;
using namespace ebba::app;

namespace {

RunLimits thesisLimits() {
  RunLimits l;
  l.accuracy_m = {0.1, 0.5};
  l.stability_dsa_deg = {30.0, 0.0};
  l.efficiency_wh_per_m = {0.7, 1.4};
  l.power_w = std::array<double, 2>{150.0, 300.0};
  return l;
}

// `n` samples of dt 0.1 s moving the projection linearly from s0 to s1 (m).
void drive(RunScorer& scorer, int n, double s0, double s1, double distance, double power,
           bool commanded = true, int failures = 0) {
  for (int k = 0; k < n; ++k) {
    RunSample s;
    s.time_s = 0.1 * k;
    s.dt = 0.1;
    s.path_s_m = s0 + (s1 - s0) * (k + 1) / n;
    s.distance_to_path_m = distance;
    s.power_w = power;
    s.commanded = commanded;
    s.failures = failures;
    scorer.sample(s);
  }
}

// One control period at s = 0.5 m, 0.3 m off the path at 225 W, that ends a step cycle of mean
// dsa `dsa_deg`.
void evaluatedCycle(RunScorer& scorer, double dsa_deg) {
  RunSample cycle;
  cycle.dt = 0.1;
  cycle.path_s_m = 0.5;
  cycle.distance_to_path_m = 0.3;
  cycle.power_w = 225.0;
  cycle.commanded = true;
  cycle.cycle_dsa_deg = dsa_deg;
  scorer.sample(cycle);
}

}  // namespace

// Half-way between every pair of limits scores 50 %: 0.3 m from the path, 1.05 Wh/m, 225 W,
// a mean dsa of 15 deg.
TEST(RunScorer, NormalizesLinearlyBetweenTheLimits) {
  RunScorer scorer(thesisLimits(), 10.0);
  // 225 W for 16.8 s over 1 m of path: 225 * 16.8 / 3600 = 1.05 Wh.
  drive(scorer, 84, 0.0, 0.5, 0.3, 225.0);
  evaluatedCycle(scorer, 10.0);
  evaluatedCycle(scorer, 20.0);
  drive(scorer, 82, 0.5, 1.0, 0.3, 225.0);
  const RunScores s = scorer.scores();
  EXPECT_NEAR(s.accuracy, 50.0, 1e-9);
  EXPECT_NEAR(s.energy_wh, 1.05, 1e-9);
  EXPECT_NEAR(s.wh_per_m, 1.05, 1e-9);
  EXPECT_NEAR(s.efficiency, 50.0, 1e-6);
  EXPECT_NEAR(s.mean_power_w, 225.0, 1e-9);
  ASSERT_TRUE(s.efficiency_power.has_value());
  EXPECT_NEAR(*s.efficiency_power, 50.0, 1e-6);
  EXPECT_NEAR(s.stability, 50.0, 1e-9);
  EXPECT_NEAR(s.progress, 0.1, 1e-12);
  EXPECT_FALSE(s.completed);
  EXPECT_EQ(s.failures, 0);
  // Overall: the mean of the three scores and the completion (10 % of the path).
  EXPECT_NEAR(s.overall, (50.0 + 50.0 + 50.0 + 10.0) / 4.0, 1e-6);
  const nlohmann::json j = s.json();
  EXPECT_DOUBLE_EQ(j["failure_penalty_points"].get<double>(), RunScorer::kFailurePenaltyPoints);
  EXPECT_NEAR(j["wh_per_m"].get<double>(), 1.05, 1e-9);
}

// The same run under the normalization of thesis 5.3.2 ([0.45, 0.9] Wh/m, [22, 11] deg):
// efficiency and stability from the run's energy per metre and mean dsa, accuracy, completion
// and failures as they were; and the scores read back from their JSON as they were written.
TEST(RunScorer, RescoresUnderOtherLimitsAndReadsBackFromJson) {
  RunScorer scorer(thesisLimits(), 10.0);
  drive(scorer, 84, 0.0, 0.5, 0.3, 225.0);
  evaluatedCycle(scorer, 14.0);
  evaluatedCycle(scorer, 16.0);
  drive(scorer, 82, 0.5, 1.0, 0.3, 225.0, true, 1);
  const RunScores s = scorer.scores();
  EXPECT_NEAR(s.mean_dsa_deg, 15.0, 1e-12);
  EXPECT_NEAR(s.stability, 50.0, 1e-9);  // 15 deg of [30, 0]
  const RunScores t = rescore(s, {0.45, 0.9}, {22.0, 11.0});
  EXPECT_NEAR(t.efficiency, 0.0, 1e-9);                          // 1.05 Wh/m beyond 0.9
  EXPECT_NEAR(t.stability, 100.0 * (15.0 - 11.0) / 11.0, 1e-9);  // 15 deg of [22, 11]
  EXPECT_DOUBLE_EQ(t.accuracy, s.accuracy);
  EXPECT_EQ(t.failures, 1);
  EXPECT_NEAR(
      t.overall,
      (t.accuracy + t.efficiency + t.stability + 10.0) / 4.0 - RunScorer::kFailurePenaltyPoints,
      1e-9);
  // The same limits again give the same scores.
  const RunScores same = rescore(s, {0.7, 1.4}, {30.0, 0.0});
  EXPECT_NEAR(same.efficiency, s.efficiency, 1e-9);
  EXPECT_NEAR(same.overall, s.overall, 1e-9);
  const RunScores back = RunScores::fromJson(nlohmann::json::parse(s.json().dump()));
  EXPECT_EQ(back.json().dump(), s.json().dump());
  // A run without an evaluated cycle has no mean dsa: its stability is 0 under any limits.
  RunScorer idle(thesisLimits(), 10.0);
  drive(idle, 10, 0.0, 0.2, 0.0, 100.0);
  EXPECT_TRUE(std::isnan(idle.scores().mean_dsa_deg));
  EXPECT_TRUE(RunScores::fromJson(idle.scores().json()).json().at("mean_dsa_deg").is_null());
  EXPECT_DOUBLE_EQ(rescore(idle.scores(), {0.45, 0.9}, {22.0, 11.0}).stability, 0.0);
}

TEST(RunScorer, ScoresAtAndBeyondTheLimits) {
  struct Case {
    double distance, wh_per_m, accuracy, efficiency;
  };
  for (const Case c :
       {Case{0.1, 0.7, 100.0, 100.0}, Case{0.05, 0.3, 100.0, 100.0}, Case{0.5, 1.4, 0.0, 0.0},
        Case{0.9, 3.0, 0.0, 0.0}, Case{0.2, 0.875, 75.0, 75.0}}) {
    RunScorer scorer(thesisLimits(), 2.0);
    // 2 m in 36 s: power = wh_per_m * 2 m * 3600 / 36 s.
    drive(scorer, 360, 0.0, 2.0, c.distance, c.wh_per_m * 2.0 * 100.0);
    const RunScores s = scorer.scores();
    EXPECT_NEAR(s.accuracy, c.accuracy, 1e-9) << c.distance;
    EXPECT_NEAR(s.wh_per_m, c.wh_per_m, 1e-9);
    EXPECT_NEAR(s.efficiency, c.efficiency, 1e-6) << c.wh_per_m;
  }
}

// Completing the path scores 100 % completion; what follows the arrival is no part of the run.
TEST(RunScorer, CompletionAndNothingAfterIt) {
  RunScorer scorer(thesisLimits(), 2.0);
  drive(scorer, 360, 0.0, 2.0, 0.1, 140.0);
  RunSample end;
  end.dt = 0.1;
  end.path_s_m = 2.0;
  end.distance_to_path_m = 0.1;
  end.power_w = 140.0;
  end.path_done = true;
  scorer.sample(end);
  const RunScores at = scorer.scores();
  EXPECT_TRUE(at.completed);
  EXPECT_DOUBLE_EQ(at.progress, 1.0);
  // Standing at the end, far off the path, for a long time: no change.
  drive(scorer, 1000, 2.0, 2.0, 0.9, 500.0, false);
  const RunScores after = scorer.scores();
  EXPECT_DOUBLE_EQ(after.accuracy, at.accuracy);
  EXPECT_DOUBLE_EQ(after.energy_wh, at.energy_wh);
  EXPECT_NEAR(after.overall, (100.0 + at.efficiency + 0.0 + 100.0) / 4.0, 1e-9);
}

// Every failure costs RunScorer::kFailurePenaltyPoints of the overall score (never below 0).
TEST(RunScorer, EachFailureCostsItsPenalty) {
  auto overallWith = [](int failures) {
    RunScorer scorer(thesisLimits(), 2.0);
    drive(scorer, 360, 0.0, 2.0, 0.1, 140.0, true, failures);
    return scorer.scores();
  };
  const RunScores none = overallWith(0), one = overallWith(1), two = overallWith(2);
  EXPECT_EQ(one.failures, 1);
  EXPECT_NEAR(none.overall - one.overall, 10.0, 1e-9);
  EXPECT_NEAR(none.overall - two.overall, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(overallWith(50).overall, 0.0);
  EXPECT_DOUBLE_EQ(one.accuracy, none.accuracy);  // the other scores are untouched
}

// A robot at the start that was never commanded scores nothing: no accuracy, no energy.
TEST(RunScorer, AnIdleRunScoresNoAccuracy) {
  RunScorer scorer(thesisLimits(), 2.0);
  drive(scorer, 600, 0.0, 0.0, 0.0, 120.0, false);
  RunScores s = scorer.scores();
  EXPECT_DOUBLE_EQ(s.accuracy, 0.0);
  EXPECT_DOUBLE_EQ(s.energy_wh, 0.0);
  EXPECT_DOUBLE_EQ(s.efficiency, 0.0);
  EXPECT_TRUE(std::isnan(s.wh_per_m));
  // Commanded: the run is under way from the first sample on, even before it has moved.
  drive(scorer, 10, 0.0, 0.0, 0.3, 120.0, true);
  s = scorer.scores();
  EXPECT_NEAR(s.accuracy, 50.0, 1e-9);
  EXPECT_NEAR(s.energy_wh, 120.0 * 1.0 / 3600.0, 1e-12);
}

// The same with a Station: standing idle at the start of the flat track (on the path) is not
// 100 % accuracy; commanded to walk, it is.
TEST(RunScorer, AnIdleStationScoresNoAccuracy) {
  Station st(loadScenario("hexapod", "flat"));
  RunScorer scorer(st);
  for (int i = 0; i < 3000; ++i) {
    ASSERT_TRUE(st.step());
    if (i % st.controlEvery() == 0) scorer.sample(st);
  }
  EXPECT_DOUBLE_EQ(scorer.scores().accuracy, 0.0);
  EXPECT_DOUBLE_EQ(scorer.energyWh(), 0.0);
  st.setVelocity({0.1, 0.0, 0.0});
  for (int i = 0; i < 3000; ++i) {
    ASSERT_TRUE(st.step());
    if (i % st.controlEvery() == 0) scorer.sample(st);
  }
  EXPECT_GT(scorer.scores().accuracy, 99.0);
  EXPECT_GT(scorer.energyWh(), 0.0);
}

// The efficiency limits are the robot's: a robot without them cannot be scored, and the error
// names its robot.yaml and the field (not another robot's numbers).
TEST(RunScorer, ARobotWithoutEfficiencyLimitsIsAnError) {
  const Scenario sc = loadScenario("hexapod", "flat");
  RobotDescription robot = *sc.robot;
  robot.scoring.efficiency_wh_per_m.reset();
  try {
    runLimits(*sc.track, robot);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), robot.yaml_file);
    EXPECT_NE(std::string(e.what()).find("scoring.efficiency_wh_per_m"), std::string::npos)
        << e.what();
  }
  const RunLimits l = runLimits(*sc.track, *sc.robot);
  EXPECT_DOUBLE_EQ(l.efficiency_wh_per_m[0], 0.7);  // thesis 5.3.1, SpaceClimber
  EXPECT_DOUBLE_EQ(l.efficiency_wh_per_m[1], 1.4);
  EXPECT_DOUBLE_EQ(l.accuracy_m[1], 0.5);  // the track's
}

// Positive fall test (thesis 5.3.1: "in the case of a tip over, the robot was set back on the
// track"): a robot tipped on its side while walking counts exactly one failure, is set back
// upright onto the path and walks on.
TEST(Station, ATippedRobotCountsOneFailureIsSetBackAndWalksOn) {
  Station st(loadScenario("hexapod", "flat"));
  RunScorer scorer(st);
  st.setVelocity({0.1, 0.0, 0.0});
  auto run = [&](double seconds) {
    const long long steps = std::llround(seconds / 0.001);
    for (long long i = 0; i < steps; ++i) {
      ASSERT_TRUE(st.step());
      if (i % st.controlEvery() == 0) scorer.sample(st);
    }
  };
  run(5.0);
  ASSERT_EQ(st.status().failures, 0);
  const double x_before = st.status().base.position.x();
  ASSERT_GT(x_before, 0.2);
  // Tip it over: rolled 100 deg onto its side, 0.3 m to the left of the path.
  Eigen::Isometry3d tipped = Eigen::Isometry3d::Identity();
  tipped.translation() = Eigen::Vector3d(x_before, 0.3, 0.3);
  tipped.linear() = Eigen::AngleAxisd(100.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).matrix();
  st.simulation().robot().setPose(tipped, st.scenario().robot->stand_pose);
  run(1.0);
  EXPECT_EQ(st.status().failures, 1);
  EXPECT_EQ(st.status().falls, 1);
  EXPECT_FALSE(st.status().tipped);
  const sim::BaseState back = st.status().base;
  EXPECT_NEAR(back.position.y(), 0.0, 0.05);  // on the path again
  EXPECT_LT(std::fabs(back.rpy().x()) * 180.0 / M_PI, 10.0);
  const double x_reset = back.position.x();
  run(15.0);
  EXPECT_EQ(st.status().failures, 1);  // exactly one
  EXPECT_EQ(st.status().falls, 1);
  EXPECT_GT(st.status().base.position.x(), x_reset + 0.8);  // walking on at about 0.1 m/s
  const RunScores s = scorer.scores();
  EXPECT_EQ(s.failures, 1);
  EXPECT_NEAR((s.accuracy + s.efficiency + s.stability + 100.0 * s.progress) / 4.0 - s.overall,
              RunScorer::kFailurePenaltyPoints, 1e-9);
}

// Stability is the mean dsa of every step cycle walked (5.3.1), the ones whose behavior changed
// and which are therefore not evaluated as experiences too: a configurator that adapts at every
// cycle is scored by what the robot did, not 0 % for want of evaluated cycles.
TEST(RunScorer, StabilityCountsTheCyclesWhoseBehaviorChanged) {
  Station st(loadScenario("hexapod", "flat"));
  RunScorer scorer(st);
  st.setVelocity({0.1, 0.0, 0.0});
  control::Behavior b = st.controller().commandedBehavior();
  const double z0 = b[control::Param::body_shift_z];
  long long cycles = st.evaluation().cyclesCompleted();
  double dsa_sum = 0.0;
  int dsa_n = 0, changes = 0;
  for (int i = 0; i < 30000; ++i) {  // 30 s
    ASSERT_TRUE(st.step());
    if (i % st.controlEvery() != 0) continue;
    scorer.sample(st);
    if (st.evaluation().cyclesCompleted() != cycles) {
      cycles = st.evaluation().cyclesCompleted();
      dsa_sum += st.evaluation().lastCyclePerformance().dsa;
      ++dsa_n;
      // A new body height in every cycle: none of them is constant.
      b[control::Param::body_shift_z] = z0 + ((++changes % 2) ? 0.01 : -0.01);
      st.setBehavior(b);
    }
  }
  ASSERT_GE(dsa_n, 6);
  EXPECT_EQ(st.experiencesEvaluated(), 0);  // every cycle discarded
  EXPECT_EQ(st.evaluation().cyclesDiscarded(), dsa_n);
  const RunScores s = scorer.scores();
  ASSERT_TRUE(std::isfinite(s.mean_dsa_deg));
  EXPECT_NEAR(s.mean_dsa_deg, dsa_sum / dsa_n, 1e-9);
  EXPECT_GT(s.mean_dsa_deg, 5.0);  // a walking hexapod, not the 0 of no cycle
  EXPECT_NEAR(s.stability, 100.0 * std::clamp(s.mean_dsa_deg / 30.0, 0.0, 1.0), 1e-9);
}

// After a failure the robot is set back onto the path, heading along it: the follower's next
// command is taken at once, not the one held from before (which turned it back towards the
// path and would turn the set-back robot off it again).
TEST(Station, ASetBackRobotTakesTheFollowersNextCommandAtOnce) {
  Station st(loadScenario("hexapod", "flat"));
  st.setFollowPath(true);
  ASSERT_TRUE(st.run(4.0));
  // Upright 0.4 m left of the path, heading 40 deg away from it: the follower turns it right.
  const Eigen::Vector3d at(st.status().base.position.x(), 0.4, 0.3);
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation() = at;
  off.linear() = Eigen::AngleAxisd(40.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).matrix();
  st.simulation().robot().setPose(off, st.scenario().robot->stand_pose);
  ASSERT_TRUE(st.run(6.0));
  ASSERT_EQ(st.status().failures, 0);
  ASSERT_LT(st.status().command.vrot * 180.0 / M_PI, -5.0) << "not turning back to the path";
  // Tipped onto its side there: one failure, set back onto the path.
  Eigen::Isometry3d tipped = Eigen::Isometry3d::Identity();
  tipped.translation() = st.status().base.position;
  tipped.linear() = Eigen::AngleAxisd(100.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).matrix();
  st.simulation().robot().setPose(tipped, st.scenario().robot->stand_pose);
  for (int i = 0; i < 50 && st.status().failures == 0; ++i) ASSERT_TRUE(st.step());
  ASSERT_EQ(st.status().failures, 1);
  ASSERT_NEAR(st.status().base.position.y(), 0.0, 0.05);
  ASSERT_TRUE(st.run(0.05));
  // On the path, heading along it: hardly any turn (the held command was below -5 deg/s).
  EXPECT_LT(std::fabs(st.status().command.vrot) * 180.0 / M_PI, 2.5);
  EXPECT_GT(st.status().command.vx, 0.05);
}
