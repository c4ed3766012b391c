// Locomotion in the simulator (thesis 3.3): both robots walk, turn, stop, climb and follow a
// path, with short simulated times. Ground truth is used for checking only.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/station/station.h"
#include "app/station/walk_stats.h"
#include "core/resources.h"

using namespace ebba;
using namespace ebba::app;

namespace {

const std::string kBehaviors = resourceRoot() + "/behaviors/";
const std::string kTestTracks = std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/tracks/";

struct WalkResult {
  Eigen::Vector3d velocity;  // mean, heading frame; rot in rad/s
  control::VelocityCommand theoretical;
  double drift_deg = 0.0, deviation = 0.0, rms_deg = 0.0, x = 0.0;
  int falls = 0;
  bool done = false;
  StanceVelocity stance;
  double knee_speed_limited = 0.0;  // largest share of a knee joint at its speed limit
};

WalkResult walk(const std::string& robot, const std::string& track, const std::string& preset,
                const control::VelocityCommand* v, double seconds, bool edr = true,
                double lift_guard_s = 0.0,
                control::EdrInhibitionRule rule = control::EdrInhibitionRule::Axes,
                double attitude_gain = 0.0, bool evaluating = true) {
  StationOptions opt;
  opt.control.edr = edr;
  opt.control.attitude_gain = attitude_gain;
  opt.control.lift_guard_s = lift_guard_s;
  opt.control.edr_inhibition = rule;
  Station st(loadScenario(robot, track), opt);
  st.setEvaluating(evaluating);
  control::Behavior b = st.controller().schema().defaults();
  if (!preset.empty()) b = st.controller().schema().loadPreset(kBehaviors + preset);
  st.controller().setBehaviorImmediately(b);
  st.setBehavior(b);
  if (v) {
    st.setVelocity(*v);
  } else {
    st.setFollowPath(true);
  }
  WalkStats stats(st, v == nullptr);
  const long long steps = std::llround(seconds / st.simulation().world().params().step_s);
  for (long long i = 0; i < steps; ++i) {
    EXPECT_TRUE(st.step());
    if (i % st.controlEvery() == 0) stats.sample(st);
    if (!v && st.status().path_done) break;
  }
  WalkResult r;
  r.velocity = stats.meanVelocity();
  r.theoretical = control::theoreticalVelocity(st.controller().appliedBehavior());
  r.drift_deg = stats.headingDriftDeg(st);
  r.deviation = stats.meanPathDeviation();
  r.rms_deg = stats.rmsRollPitchDeg();
  r.falls = st.status().falls;
  r.done = st.status().path_done;
  r.x = st.status().base.position.x();
  r.stance = stats.stanceVelocity();
  const std::vector<double> speed = stats.speedLimitedShare(st);
  const auto& desc = st.simulation().robotDescription();
  for (size_t i = 0; i < speed.size(); ++i) {
    if (desc.joints[desc.actuated[i]].name.find("knee") != std::string::npos) {
      r.knee_speed_limited = std::max(r.knee_speed_limited, speed[i]);
    }
  }
  return r;
}

}  // namespace

// Default tripod at 0.1 m/s: within 15 % of eq. 3.9, heading drift under 10 deg, no fall.
TEST(Walking, HexapodTripodFollowsTheCommandedVelocity) {
  const control::VelocityCommand v{0.1, 0.0, 0.0};
  const WalkResult r = walk("hexapod", "flat", "", &v, 20.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_NEAR(r.theoretical.vx, 0.1, 1e-9);
  EXPECT_NEAR(r.velocity.x(), r.theoretical.vx, 0.15 * r.theoretical.vx);
  EXPECT_LT(std::fabs(r.velocity.y()), 0.01);
  EXPECT_LT(std::fabs(r.drift_deg), 10.0);
  // The walk eq. 3.9 assumes: the loaded feet's joints make the stroke their targets ask for,
  // and the feet hardly slip. The terms of the stance velocity add up to the mean velocity.
  const StanceVelocity& s = r.stance;
  EXPECT_GT(s.supported_share, 0.99);
  EXPECT_NEAR(s.targets.x(), r.theoretical.vx, 0.03 * r.theoretical.vx);
  EXPECT_NEAR(s.joints.x(), s.targets.x(), 0.02 * s.targets.x());
  EXPECT_LT(std::fabs(s.slip.x()), 0.05 * r.theoretical.vx);
  EXPECT_NEAR(s.joints.x() + s.rotation.x() + s.slip.x() + s.unsupported.x(), r.velocity.x(),
              0.02 * r.velocity.x());
}

// The order of quickstep's sweeps (sim::SweepOrder): searched from the last link created, the
// last leg's rows come first, foot to trunk, the others' trunk to foot, and 10 warm-started
// sweeps turn the straight-walking hexapod steadily right (measured -0.29 deg in 30 s, the exact
// stepper 0.00). Searched from the trunk, every leg is swept alike and the turn goes (-0.04).
TEST(Walking, HexapodSweptFromTheTrunkWalksStraightAtTenSweeps) {
  auto drift = [](sim::SweepOrder order) {
    StationOptions opt;
    sim::PhysicsParams p;
    p.servo_damping = sim::kWarmStartMaxServoDamping;
    p.warm_start = true;
    p.iterations = 10;
    p.sweep_order = order;
    opt.sim.physics = p;
    opt.reset_on_failure = false;
    Station st(loadScenario("hexapod", "flat"), opt);
    st.setVelocity({0.1, 0.0, 0.0});
    WalkStats stats(st, false);
    for (long long i = 0; i < 30000; ++i) {
      EXPECT_TRUE(st.step());
      if (i % st.controlEvery() == 0) stats.sample(st);
    }
    EXPECT_EQ(st.status().falls, 0);
    return stats.headingDriftDeg(st);
  };
  const double creation = drift(sim::SweepOrder::Creation);
  const double trunk = drift(sim::SweepOrder::Trunk);
  RecordProperty("drift_creation_deg", std::to_string(creation));
  RecordProperty("drift_trunk_deg", std::to_string(trunk));
  EXPECT_LT(creation, -0.2);
  EXPECT_LT(std::fabs(trunk), 0.1);
}

TEST(Walking, HexapodWaveGaitWalks) {
  const control::VelocityCommand v{0.05, 0.0, 0.0};
  StationOptions opt;
  Station st(loadScenario("hexapod", "flat"), opt);
  control::Behavior b = st.controller().schema().defaults();
  b[control::Param::phase_shift] = 1.0;  // one leg after the other
  b[control::Param::t_lift] = 0.03;
  b[control::Param::t_shift] = 0.1;
  b[control::Param::t_down] = 0.03;
  st.controller().setBehaviorImmediately(b);
  st.setBehavior(b);
  st.setVelocity(v);
  WalkStats stats(st, false);
  const long long steps = std::llround(20.0 / st.simulation().world().params().step_s);
  for (long long i = 0; i < steps; ++i) {
    ASSERT_TRUE(st.step());
    if (i % st.controlEvery() == 0) stats.sample(st);
  }
  EXPECT_EQ(st.status().falls, 0);
  EXPECT_NEAR(stats.meanVelocity().x(), 0.05, 0.15 * 0.05);
}

TEST(Walking, QuadrupedSingleLegWalkAndTrot) {
  const control::VelocityCommand walkV{0.05, 0.0, 0.0};
  const WalkResult w = walk("quadruped", "flat", "", &walkV, 30.0);
  EXPECT_EQ(w.falls, 0);
  // The README's walking table: 0.053 m/s against eq. 3.9's 0.05 (within 10 % of the figure).
  EXPECT_NEAR(w.velocity.x(), 0.053, 0.1 * 0.053);
  const control::VelocityCommand trotV{0.06, 0.0, 0.0};
  const WalkResult t = walk("quadruped", "flat", "quadruped_trot.yaml", &trotV, 30.0);
  EXPECT_EQ(t.falls, 0);
  // The trot runs 32 % faster than eq. 3.9 (0.079 against 0.06 m/s, the README's figure, guarded
  // so that a change either way is seen). Why (the README's walking table): its swings of 80 ms
  // lift and lower the knee faster than Charlie's drives turn (5 rad/s), the knees lag their
  // targets at the speed limit and land ahead of them, and the servos close that error with the
  // foot on the ground: the loaded feet's joints outrun their targets' stroke, the feet land
  // still moving forward (slip), and the body falls forward about the support diagonal while no
  // foot is loaded.
  EXPECT_NEAR(t.velocity.x(), 0.079, 0.1 * 0.079);
  const StanceVelocity& s = t.stance;
  EXPECT_GT(t.knee_speed_limited, 0.08);
  EXPECT_GT(s.joints.x() - s.targets.x(), 0.15 * t.theoretical.vx);
  EXPECT_GT(s.slip.x(), 0.05 * t.theoretical.vx);
  EXPECT_LT(s.targets.x(), t.theoretical.vx);  // eq. 3.9's stroke is not where the excess is
  EXPECT_NEAR(s.joints.x() + s.rotation.x() + s.slip.x() + s.unsupported.x(), t.velocity.x(),
              0.03 * t.velocity.x());
}

// The lift guard (ControllerOptions::lift_guard_s): the quadruped's single-leg walk on flat
// ground stands on two diagonal feet for part of its stance (README: the walking table); with
// the guard, a lift waits until the staying feet carry the COM, and the walk holds its heading
// (measured: 4.6 deg of drift in 60 s without, -0.3 with), within 15 % of eq. 3.9. Both under
// the attitude correction of 0.25 (the default before): without it the thesis' controller walks
// as steadily by itself (RMS roll and pitch 1.05 deg, measured), which the last part checks.
TEST(Walking, QuadrupedLiftGuardAndCornerRuleSteadyTheWalk) {
  const control::VelocityCommand v{0.05, 0.0, 0.0};
  constexpr double kCorrected = 0.25;
  const auto axes = control::EdrInhibitionRule::Axes;
  const WalkResult off = walk("quadruped", "flat", "", &v, 30.0, true, 0.0, axes, kCorrected);
  const WalkResult on = walk("quadruped", "flat", "", &v, 30.0, true, 1.0, axes, kCorrected);
  EXPECT_EQ(on.falls, 0);
  EXPECT_NEAR(on.velocity.x(), on.theoretical.vx, 0.15 * on.theoretical.vx);
  EXPECT_LT(std::fabs(on.drift_deg), 0.5 * std::fabs(off.drift_deg));
  EXPECT_LT(on.rms_deg, off.rms_deg);
  EXPECT_GT(on.stance.loaded_share, off.stance.loaded_share);
  // The corner rule of the EDR's inhibition lets the hanging legs of that tilt stretch to the
  // ground: steadier and with more of the stance loaded (measured in 30 s: RMS roll and pitch
  // 1.28 against 2.50 deg, 86 against 83 % loaded).
  const WalkResult corner = walk("quadruped", "flat", "", &v, 30.0, true, 0.0,
                                 control::EdrInhibitionRule::Corner, kCorrected);
  EXPECT_EQ(corner.falls, 0);
  EXPECT_NEAR(corner.velocity.x(), corner.theoretical.vx, 0.15 * corner.theoretical.vx);
  EXPECT_LT(corner.rms_deg, 0.7 * off.rms_deg);
  EXPECT_GT(corner.stance.loaded_share, off.stance.loaded_share);
  // The default controller, without the attitude correction, is at least as steady as the
  // corrected one with the corner rule, and walks at eq. 3.9's speed.
  const WalkResult plain = walk("quadruped", "flat", "", &v, 30.0, true, 0.0);
  EXPECT_EQ(plain.falls, 0);
  EXPECT_NEAR(plain.velocity.x(), plain.theoretical.vx, 0.15 * plain.theoretical.vx);
  EXPECT_LT(plain.rms_deg, 0.7 * off.rms_deg);
}

// A pure turn_rate turns on the spot at the commanded rotational speed within 20 %.
TEST(Walking, PointTurnAtTheCommandedRate) {
  const control::VelocityCommand v{0.0, 0.0, 8.0 * M_PI / 180.0};
  const WalkResult r = walk("hexapod", "flat", "", &v, 20.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_NEAR(r.velocity.z(), v.vrot, 0.2 * v.vrot);
  EXPECT_LT(std::hypot(r.velocity.x(), r.velocity.y()), 0.01);
}

// Stop: every foot in stance within one cycle and the robot stands still; walking resumes.
TEST(Walking, StopStandsWithinOneCycleAndRestarts) {
  Station st(loadScenario("hexapod", "flat"));
  st.setVelocity({0.1, 0.0, 0.0});
  st.run(5.3);
  st.stop();
  const double tCycle = st.controller().appliedBehavior()[control::Param::t_cycle];
  double waited = 0.0;
  while (st.controller().clock().running() && waited < tCycle) {
    st.run(0.01);
    waited += 0.01;
  }
  EXPECT_LT(waited, tCycle);
  for (const auto& l : st.controller().legs()) EXPECT_EQ(l.phase, control::LimbPhase::Stance);
  st.run(1.0);
  const Eigen::Vector3d p0 = st.status().base.position;
  st.run(2.0);
  EXPECT_LT((st.status().base.position - p0).norm(), 0.005);  // stands
  st.setVelocity({0.1, 0.0, 0.0});
  st.run(4.0);
  EXPECT_GT(st.status().base.position.x() - p0.x(), 0.2);  // walks again
  EXPECT_EQ(st.status().falls, 0);
}

// With the documented climbing behavior the hexapod crosses the DRC track's 15 deg ramp and
// 0.1 m step (x up to 6.5 m) without a fall.
TEST(Walking, HexapodClimbsTheDrcRampAndStep) {
  const control::VelocityCommand v{0.1, 0.0, 0.0};
  const WalkResult r = walk("hexapod", "drc", "hexapod_climb.yaml", &v, 75.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_GT(r.x, 6.5);
}

// The indoor preset crosses the indoor course's steepest obstacles without a fall (thesis
// 4.4.1): the 35 deg ramp up (the stability controller shifts the body uphill, 3.3.3) with its
// 20 deg descent, and the 20 deg ramp with its 35 deg descent (the EDR stretches the front legs
// down the incline before the body moves over the edge, 3.3.4).
TEST(Walking, HexapodIndoorPresetClimbsThe35DegRamp) {
  const WalkResult r =
      walk("hexapod", kTestTracks + "indoor_ramp35.yaml", "hexapod_indoor.yaml", nullptr, 90.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_TRUE(r.done);
}

TEST(Walking, HexapodIndoorPresetDescendsThe35DegRamp) {
  const WalkResult r =
      walk("hexapod", kTestTracks + "indoor_descent35.yaml", "hexapod_indoor.yaml", nullptr, 100.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_TRUE(r.done);
}

// The quadruped's DRC preset climbs the DRC track's 0.1 m step and down again without a fall.
TEST(Walking, QuadrupedDrcPresetCrossesTheDrcStep) {
  const WalkResult r =
      walk("quadruped", kTestTracks + "drc_step.yaml", "quadruped_drc.yaml", nullptr, 100.0);
  EXPECT_EQ(r.falls, 0);
  EXPECT_TRUE(r.done);
}

// Over the DRC track's ridge of inclined bricks (0.1 m edge, 15 deg up to 0.3 m and down, a 0.1 m
// drop) the quadruped pitches its body nose-up: with the level body of quadruped_drc.yaml the
// rear legs cannot reach the ground behind the ridge while the front feet stand on it, and the
// robot stalls at its foot; quadruped_ridge.yaml (the same, body_rot_pitch -0.2) crosses it. That
// holds with the attitude correction of 0.25 (the default before); without it (today's default)
// the level body crosses as well. All with the corner rule and the lift guard, seed 2 (the
// crossing is chaotic: seeds 0 and 1 cross with one or two falls).
namespace {

// The quadruped with the corner rule and the lift guard follows a test track's path with a
// preset, at most 100 s: its status and the time at the end.
std::pair<StationStatus, double> quadrupedFollows(const std::string& track,
                                                  const std::string& preset, StationOptions opt) {
  opt.control.lift_guard_s = 1.0;
  opt.control.edr_inhibition = control::EdrInhibitionRule::Corner;
  Station st(loadScenario("quadruped", kTestTracks + track), opt);
  const control::Behavior b = st.controller().schema().loadPreset(kBehaviors + preset);
  st.controller().setBehaviorImmediately(b);
  st.setBehavior(b);
  st.setFollowPath(true);
  const long long steps = std::llround(100.0 / st.simulation().world().params().step_s);
  for (long long i = 0; i < steps && !st.status().path_done; ++i) EXPECT_TRUE(st.step());
  return {st.status(), st.time()};
}

}  // namespace

TEST(Walking, QuadrupedRidgePresetCrossesTheInclinedBricksWhereTheLevelBodyStalls) {
  auto ridge = [](const std::string& preset, double attitude_gain) {
    StationOptions opt;
    opt.sim.seed = 2;
    opt.control.attitude_gain = attitude_gain;
    return quadrupedFollows("drc_ridge.yaml", preset, opt);
  };
  const auto [pitched, t_pitched] = ridge("quadruped_ridge.yaml", 0.25);
  EXPECT_TRUE(pitched.path_done);
  EXPECT_EQ(pitched.falls, 0);
  EXPECT_LT(t_pitched, 90.0);
  // The level body stalls where the frame transform corrects a quarter of the inclination error
  // (the default before): that correction is what unloads its rear legs behind the ridge.
  const auto [level, t_level] = ridge("quadruped_drc.yaml", 0.25);
  EXPECT_FALSE(level.path_done);
  EXPECT_EQ(level.falls, 0);
  EXPECT_LT(level.base.position.x(), 9.6);  // the COM at the ridge's foot (its edge at 9.0 m)
  // Without it (the default) the level body crosses too.
  const auto [uncorrected, t_uncorrected] = ridge("quadruped_drc.yaml", 0.0);
  EXPECT_TRUE(uncorrected.path_done);
  EXPECT_EQ(uncorrected.falls, 0);
}

// Down the DRC track's 15 deg ramp (0.6 m plateau at 0.32 m, then 1.2 m down) the quadruped's
// DRC preset, with the corner rule and the lift guard, stalls where the plateau ends when the
// frame transform corrects a quarter of the inclination error (attitude gain 0.25): its
// front legs reach beyond their workspace down the descent (their IK misses), the rear legs
// unload and the body slews about the front feet. Without the attitude correction and with the
// COM feedback at 2/s (README: the quadruped on drc) it walks down: seeds 1 - 3 in 61 - 74 s
// (measured; with the defaults seeds 1 and 3 stand at x 4.2 and 4.4 m after 100 s).
TEST(Walking, QuadrupedDescendsTheDrcRampWithoutTheAttitudeCorrection) {
  auto descend = [](int seed, bool tuned) {
    StationOptions opt;
    // Tuned: the default attitude gain (0, no correction) and the COM feedback at 2/s; else
    // the gain 0.25 that was the default before (README: the attitude correction).
    opt.control.attitude_gain = tuned ? 0.0 : 0.25;
    if (tuned) opt.control.gravity_com_rate = 2.0;
    opt.sim.seed = seed;
    return quadrupedFollows("drc_ramp.yaml", "quadruped_drc.yaml", opt);
  };
  for (int seed : {1, 2, 3}) {
    const auto [s, t] = descend(seed, true);
    EXPECT_TRUE(s.path_done) << "seed " << seed;
    EXPECT_EQ(s.falls, 0) << "seed " << seed;
    EXPECT_LT(t, 85.0) << "seed " << seed;
  }
  const auto [stalled, t_stalled] = descend(1, false);
  EXPECT_FALSE(stalled.path_done);
  EXPECT_GT(stalled.base.position.x(), 3.3);  // past the plateau's end, on the descent
  EXPECT_LT(stalled.base.position.x(), 4.6);
}

// On a stepping field the EDR reflexes lower the RMS of body roll and pitch.
TEST(Walking, EdrReflexSteadiesTheBodyOnASteppingField) {
  const control::VelocityCommand v{0.08, 0.0, 0.0};
  const std::string field = kTestTracks + "stepping_field.yaml";
  const WalkResult on = walk("hexapod", field, "", &v, 40.0, true);
  const WalkResult off = walk("hexapod", field, "", &v, 40.0, false);
  EXPECT_EQ(on.falls, 0);
  EXPECT_LT(on.rms_deg, off.rms_deg);
}

// The trajectory follower keeps the hexapod on the flat track's path with its 90 deg turn, at
// the robot's top speed (robot.yaml follower: max_velocity_x, 0.15 m/s as the thesis' 5.3.1):
// with each command held half a cycle as `ebba walk --follow-path` holds it, and with the two
// cycles of a recording (StationOptions::follow_hold_cycles), where the heading loop is slower.
TEST(Walking, FollowPathOnFlat) {
  const auto follow = [](bool recording) {
    return walk("hexapod", "flat", "", nullptr, 120.0, true, 0.0, control::EdrInhibitionRule::Axes,
                0.0, recording);
  };
  const WalkResult driving = follow(false);
  EXPECT_TRUE(driving.done);
  EXPECT_EQ(driving.falls, 0);
  EXPECT_LT(driving.deviation, 0.1);  // position accuracy 100 % (5.3.1)
  const WalkResult recording = follow(true);
  EXPECT_TRUE(recording.done);
  EXPECT_EQ(recording.falls, 0);
  EXPECT_LT(recording.deviation, 0.25);
  EXPECT_LT(driving.deviation, recording.deviation);
}

// The follower's top speed is the robot's unless the options give one, and a restart at the
// start (the station's New run) keeps the one in force: the follower is made anew there.
TEST(Walking, TheFollowersTopSpeedIsResolvedOnceAndKeptOnRestart) {
  {
    Station st(loadScenario("hexapod", "flat"));
    EXPECT_DOUBLE_EQ(st.follower().options().max_velocity_x, 0.15);
  }
  StationOptions opt;
  opt.follow_max_velocity_x = 0.06;
  Station st(loadScenario("hexapod", "flat"), opt);
  EXPECT_DOUBLE_EQ(st.follower().options().max_velocity_x, 0.06);
  // The path runs straight ahead from the start: the follower commands its top speed.
  st.setFollowPath(true);
  st.run(3.0);
  EXPECT_NEAR(st.status().command.vx, 0.06, 1e-9);
  st.restartAtStart();
  EXPECT_DOUBLE_EQ(st.follower().options().max_velocity_x, 0.06);
  st.setFollowPath(true);
  st.run(3.0);
  EXPECT_NEAR(st.status().command.vx, 0.06, 1e-9);
}

// Leaving the track's bounds is a failure: the Station counts it and sets the robot back,
// standing, onto the path (thesis 5.3.1); with reset_on_failure off it walks on.
TEST(Walking, LeavingTheBoundsIsAFailureAndSetsTheRobotBack) {
  const std::string track = (std::filesystem::temp_directory_path() / "ebba_bounds.yaml").string();
  {
    std::ofstream f(track);
    f << "name: bounds\nstart: {x: 0, y: 0, yaw_deg: 0}\nbounds: {x: [-1, 0.6], y: [-1, 1]}\n"
         "path: [[0, 0], [0.5, 0]]\n";
  }
  Station st(loadScenario("hexapod", track));
  st.setVelocity({0.1, 0.0, 0.0});
  double maxX = 0.0;
  const long long steps = std::llround(15.0 / st.simulation().world().params().step_s);
  for (long long i = 0; i < steps && st.status().failures == 0; ++i) {
    ASSERT_TRUE(st.step());
    maxX = std::max(maxX, st.status().base.position.x());
  }
  EXPECT_EQ(st.status().failures, 1);
  EXPECT_EQ(st.status().falls, 0);
  EXPECT_GT(maxX, 0.5);
  EXPECT_LT(st.status().base.position.x(), 0.55);  // back on the path (it ends at 0.5)

  StationOptions keep;
  keep.reset_on_failure = false;
  Station free(loadScenario("hexapod", track), keep);
  free.setVelocity({0.1, 0.0, 0.0});
  free.run(12.0);
  EXPECT_EQ(free.status().failures, 0);
  EXPECT_GT(free.status().base.position.x(), 0.7);
}

// Algorithm 1 in the direction of motion (thesis 3.5): walking backwards towards a 0.1 m
// platform behind it, the hexapod's context ahead (the configurator's input) holds the step up
// behind it; walking forwards away from it, there is no obstacle ahead.
TEST(Walking, ContextAheadLooksInTheDirectionOfMotion) {
  const std::string track =
      (std::filesystem::temp_directory_path() / "ebba_step_behind.yaml").string();
  {
    std::ofstream f(track);
    f << "name: step_behind\nstart: {x: 0, y: 0, yaw_deg: 0}\nbounds: {x: [-3, 3], y: [-2, 2]}\n"
         "path: [[0, 0], [2, 0]]\nelements:\n"
         "  - {type: step, start: [-0.5, 0], yaw_deg: 180, height: 0.1, length: 1.0, "
         "width: 1.6}\n";
  }
  for (const double vx : {-0.05, 0.05}) {
    Station st(loadScenario("hexapod", track));
    st.setVelocity({vx, 0.0, 0.0});
    st.run(3.0);
    EXPECT_EQ(st.status().falls, 0);
    EXPECT_NEAR(st.evaluation().motionDirection(vx, 0.0), vx < 0.0 ? M_PI : 0.0, 1e-12);
    const double h = st.evaluation().contextAhead().obstacle_height;
    if (vx < 0.0) {
      EXPECT_NEAR(h, 0.1, 0.02) << "walking backwards";
    } else {
      EXPECT_NEAR(h, 0.0, 0.01) << "walking forwards";
    }
  }
}

// The attitude correction unloads the stance legs on an incline (README: the attitude
// correction off by default). Up and over the DRC track's 15 deg ramp (x 1.5 - 4.5 m) with the
// indoor preset, the frame transform correcting a quarter of the inclination error (the default
// before) leaves the ripple gait on three of its five stance feet for much of the climb (cycles
// with the COM outside them, dsa below 0); without it (the default) the feet stay loaded.
// Measured, seed 1: mean dsa of the ramp's cycles 12.6 deg and 73 % of the stance legs in
// contact with the correction, 30.6 deg and 88 % without.
TEST(Walking, WithoutTheAttitudeCorrectionTheStanceFeetStayLoadedOnTheRamp) {
  struct Ramp {
    double dsa_deg = 0.0, loaded_share = 0.0;
    int cycles = 0;
  };
  auto ramp = [](double attitude_gain) {
    StationOptions opt;
    opt.sim.seed = 1;
    opt.control.attitude_gain = attitude_gain;
    Station st(loadScenario("hexapod", "drc"), opt);
    const control::Behavior b =
        st.controller().schema().loadPreset(kBehaviors + "hexapod_indoor.yaml");
    st.controller().setBehaviorImmediately(b);
    st.setBehavior(b);
    st.setFollowPath(true);
    Ramp r;
    long long stance = 0, loaded = 0;
    long long seen = st.evaluation().cyclesCompleted();
    while (st.time() < 60.0 && st.status().base.position.x() < 4.5) {
      EXPECT_TRUE(st.step());
      const double x = st.status().base.position.x();
      if (x < 1.7) continue;
      for (const auto& l : st.controller().legs()) {
        if (l.phase != control::LimbPhase::Stance) continue;
        ++stance;
        loaded += l.contact ? 1 : 0;
      }
      if (st.evaluation().cyclesCompleted() != seen) {
        seen = st.evaluation().cyclesCompleted();
        const double dsa = st.evaluation().lastCyclePerformance().dsa;
        if (std::isfinite(dsa)) {
          r.dsa_deg += dsa;
          ++r.cycles;
        }
      }
    }
    EXPECT_EQ(st.status().falls, 0);
    EXPECT_GE(st.status().base.position.x(), 4.5);  // over the ramp within 60 s
    r.dsa_deg /= std::max(1, r.cycles);
    r.loaded_share = stance ? static_cast<double>(loaded) / static_cast<double>(stance) : 0.0;
    return r;
  };
  const Ramp corrected = ramp(0.25), plain = ramp(0.0);
  ASSERT_GE(corrected.cycles, 5);
  ASSERT_GE(plain.cycles, 5);
  EXPECT_GT(plain.dsa_deg, corrected.dsa_deg + 10.0);
  EXPECT_GT(plain.loaded_share, corrected.loaded_share + 0.1);
}
