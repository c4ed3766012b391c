// Unit tests of the CPG modules (thesis 3.3): clock and stop logic, gait offsets, eq. 3.8/3.9,
// foot trajectories, interpolator, trajectory follower.
#include <gtest/gtest.h>

#include <cmath>

#include "control/behavior_interpolator.h"
#include "control/gait_generator.h"
#include "control/limb_controller.h"
#include "control/period_coordinator.h"
#include "control/trajectory_follower.h"
#include "control/velocity_helper.h"
#include "control/walking_controller.h"
#include "core/resources.h"

using namespace ebba;
using namespace ebba::control;

TEST(PeriodCoordinator, IncrementIsEq33) {
  EXPECT_DOUBLE_EQ(PeriodCoordinator::increment(0.01, 2.0), 0.005);
  PeriodCoordinator c;
  for (int i = 0; i < 100; ++i) c.update(0.01, 2.0, true, true);
  EXPECT_NEAR(c.clock(), 0.5, 1e-12);
}

TEST(PeriodCoordinator, StopWaitsForAllLegsAndRewindsToTheStopPoint) {
  PeriodCoordinator c;
  for (int i = 0; i < 30; ++i) c.update(0.01, 1.0, true, false);
  const double atStop = c.clock();
  c.update(0.01, 1.0, false, false);  // stop requested while a leg swings
  EXPECT_EQ(c.state(), PeriodCoordinator::State::Stopping);
  EXPECT_FALSE(c.liftAllowed());
  EXPECT_DOUBLE_EQ(c.stopClock(), atStop);
  for (int i = 0; i < 10; ++i) c.update(0.01, 1.0, false, false);  // still swinging: runs on
  EXPECT_GT(c.clock(), atStop + 0.09);
  c.update(0.01, 1.0, false, true);  // everything stands
  EXPECT_EQ(c.state(), PeriodCoordinator::State::Stopped);
  EXPECT_DOUBLE_EQ(c.clock(), atStop);  // rewound: the leg due at the stop lifts first
  const double frozen = c.clock();
  for (int i = 0; i < 10; ++i) c.update(0.01, 1.0, false, true);
  EXPECT_DOUBLE_EQ(c.clock(), frozen);
  c.update(0.01, 1.0, true, true);
  EXPECT_EQ(c.state(), PeriodCoordinator::State::Running);
  EXPECT_GT(c.clock(), frozen);
}

TEST(PeriodCoordinator, WalkingAgainWhileStoppingContinuesWithoutRewind) {
  PeriodCoordinator c;
  for (int i = 0; i < 30; ++i) c.update(0.01, 1.0, true, false);
  c.update(0.01, 1.0, false, false);
  const double t = c.clock();
  c.update(0.01, 1.0, true, false);
  EXPECT_EQ(c.state(), PeriodCoordinator::State::Running);
  EXPECT_GT(c.clock(), t);
}

TEST(GaitGenerator, FourLegs) {
  GaitGenerator g(4);  // fl, fr, rl, rr
  const auto trot = g.offsets(0.0);
  EXPECT_DOUBLE_EQ(trot[0], 0.0);  // fl and rr together
  EXPECT_DOUBLE_EQ(trot[3], 0.0);
  EXPECT_DOUBLE_EQ(trot[1], 0.5);  // fr and rl half a cycle later
  EXPECT_DOUBLE_EQ(trot[2], 0.5);
  const auto walk = g.offsets(1.0);  // lateral sequence: LF, RH, RF, LH, evenly spread
  EXPECT_DOUBLE_EQ(walk[0], 0.0);
  EXPECT_DOUBLE_EQ(walk[3], 0.25);
  EXPECT_DOUBLE_EQ(walk[1], 0.5);
  EXPECT_DOUBLE_EQ(walk[2], 0.75);
  const auto mixed = g.offsets(0.2);
  EXPECT_NEAR(mixed[3], 0.05, 1e-12);
  EXPECT_NEAR(mixed[2], 0.55, 1e-12);
}

TEST(GaitGenerator, SixLegs) {
  GaitGenerator g(6);  // fl, fr, ml, mr, rl, rr
  const auto tripod = g.offsets(0.0);
  for (int l : {0, 3, 4}) EXPECT_DOUBLE_EQ(tripod[l], 0.0) << l;  // fl, mr, rl
  for (int l : {1, 2, 5}) EXPECT_DOUBLE_EQ(tripod[l], 0.5) << l;  // fr, ml, rr
  const auto wave = g.offsets(1.0);
  std::vector<double> sorted = wave;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(sorted[i], i / 6.0, 1e-12);  // evenly spread
  EXPECT_NEAR(wave[3], 1.0 / 6.0, 1e-12);                              // mr follows fl
}

TEST(GaitGenerator, TwoAndFiveLegs) {
  const auto two = GaitGenerator(2).offsets(0.0);
  EXPECT_DOUBLE_EQ(two[0], 0.0);
  EXPECT_DOUBLE_EQ(two[1], 0.5);
  const auto five = GaitGenerator(5).offsets(1.0);
  std::vector<double> sorted = five;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 1; i < 5; ++i) EXPECT_GT(sorted[i] - sorted[i - 1], 0.1);  // no two together
}

TEST(GaitGenerator, MaxSwingIsEq38) {
  EXPECT_DOUBLE_EQ(maxSwingTime(0.0, 6), 0.5);
  EXPECT_DOUBLE_EQ(maxSwingTime(1.0, 6), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(maxSwingTime(1.0, 4), 0.25);
  EXPECT_DOUBLE_EQ(maxSwingTime(0.2, 4), 0.5 - 0.2 * 0.25);
  EXPECT_DOUBLE_EQ(maxSwingTime(0.5, 6), 0.5 - 0.5 * (0.5 - 1.0 / 6.0));
  // The limit keeps a swing from overlapping the next leg of the gait: with phase_shift 1 and
  // the max swing, at most one leg of the four is in the air at any phase.
  const auto o = GaitGenerator(4).offsets(1.0);
  for (double ph = 0.0; ph < 1.0; ph += 0.01) {
    int air = 0;
    for (double lift : o) air += std::fmod(ph - lift + 2.0, 1.0) < 0.25 - 1e-9;
    EXPECT_LE(air, 1) << ph;
  }
}

TEST(VelocityHelper, Eq39AndItsInverse) {
  Behavior b;
  b[Param::t_cycle] = 2.0;
  b[Param::t_shift] = 0.3;
  b[Param::step_length_x] = 0.14;
  b[Param::turn_rate] = 0.1;
  const VelocityCommand v = theoreticalVelocity(b);
  EXPECT_NEAR(v.vx, 0.14 / (0.7 * 2.0), 1e-12);
  EXPECT_NEAR(v.vrot, 0.1 / 1.4, 1e-12);
  const RobotDescription r = loadRobotDescription(resolveRobotDir("hexapod"));
  const BehaviorSchema s = BehaviorSchema::fromRobot(r);
  Behavior d = s.defaults();
  const Behavior cmd = behaviorForVelocity(d, {0.08, -0.02, 0.05}, s);
  const VelocityCommand back = theoreticalVelocity(cmd);
  EXPECT_NEAR(back.vx, 0.08, 1e-12);
  EXPECT_NEAR(back.vy, -0.02, 1e-12);
  EXPECT_NEAR(back.vrot, 0.05, 1e-12);
  std::vector<ClampReport> report;
  const Behavior fast = behaviorForVelocity(d, {5.0, 0, 0}, s, &report);
  ASSERT_EQ(report.size(), 1u);
  EXPECT_EQ(report[0].name, "step_length_x");
  EXPECT_DOUBLE_EQ(fast[Param::step_length_x], s.limits(Param::step_length_x).max);
}

TEST(BehaviorSchema, ClampsAndReportsAndReadsPresets) {
  const RobotDescription r = loadRobotDescription(resolveRobotDir("quadruped"));
  const BehaviorSchema s = BehaviorSchema::fromRobot(r);
  EXPECT_DOUBLE_EQ(s.limits(Param::t_cycle).min, 2.0);  // Table 7.1
  EXPECT_DOUBLE_EQ(s.limits(Param::body_shift_z).def, 0.42);
  const YamlNode preset = YamlNode::loadString("t_cycle: 20\nphase_shift: 0.5\n", "p.yaml");
  std::vector<ClampReport> report;
  const Behavior b = s.fromPreset(preset, s.defaults(), &report);
  EXPECT_DOUBLE_EQ(b[Param::t_cycle], 8.0);
  EXPECT_DOUBLE_EQ(b[Param::phase_shift], 0.5);
  ASSERT_EQ(report.size(), 1u);
  EXPECT_DOUBLE_EQ(report[0].requested, 20.0);
  const YamlNode bad = YamlNode::loadString("t_cycle: 3\nt_cylce: 3\n", "bad.yaml");
  try {
    s.fromPreset(bad, s.defaults());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("t_cylce"), std::string::npos);
  }
}

TEST(BehaviorInterpolator, BlendsLinearlyOverTheBlendTime) {
  Behavior a, b;
  b[Param::t_cycle] = 4.0;
  a[Param::t_cycle] = 2.0;
  BehaviorInterpolator in(a, 2.0);
  in.setTarget(b);
  EXPECT_TRUE(in.blending());
  for (int i = 0; i < 100; ++i) in.update(0.01);
  EXPECT_NEAR(in.current()[Param::t_cycle], 3.0, 1e-9);
  // A new target mid-blend starts from where the blend is.
  Behavior c = a;
  in.setTarget(c);
  in.update(0.01);
  EXPECT_NEAR(in.current()[Param::t_cycle], 3.0 - 1.0 * 0.005, 1e-9);
  for (int i = 0; i < 300; ++i) in.update(0.01);
  EXPECT_FALSE(in.blending());
  EXPECT_EQ(in.current(), c);
}

// The foot target of a limb is continuous at every phase boundary and when parameters change
// mid-swing (they are latched at lift-off).
TEST(LimbController, FootTrajectoryIsContinuous) {
  LimbController limb(Eigen::Vector3d(0.3, 0.4, 0.02), 0.02);
  EdrParams noReflex;
  noReflex.enabled = false;  // no sensor here: the open-loop pattern alone
  limb.setEdr(noReflex);
  SwingParams p;
  p.t_lift = 0.1;
  p.t_shift = 0.3;
  p.t_down = 0.1;
  p.step_height = 0.08;
  p.phase_shortage = 0.4;
  p.nominal = Eigen::Vector2d(0.3, 0.4);
  p.landing = Eigen::Vector2d(0.37, 0.42);
  StanceMotion m;
  m.v = Eigen::Vector2d(0.1, 0.0);
  m.w = 0.05;
  const double dt = 0.01, tCycle = 2.0;
  Eigen::Vector3d prev = limb.foot();
  LimbPhase prevPhase = limb.phase();
  int boundaries = 0;
  double maxZ = 0.0;
  for (int cycle = 0; cycle < 3; ++cycle) {
    limb.startSwing(p);
    for (double u = 0.0; u < 1.0; u += dt / tCycle) {
      limb.update(u, dt, m, false);
      const Eigen::Vector3d f = limb.foot();
      // Fast parts move at most a few cm per period.
      EXPECT_LT((f - prev).norm(), 0.02) << "cycle " << cycle << " u " << u;
      if (limb.phase() != prevPhase) ++boundaries;
      prevPhase = limb.phase();
      prev = f;
      maxZ = std::max(maxZ, f.z());
    }
    p.step_height = 0.12;  // changed between swings
    p.landing.x() += 0.02;
  }
  EXPECT_GE(boundaries, 12);             // lift, shift, down, stance in each cycle
  EXPECT_NEAR(maxZ, 0.02 + 0.12, 0.01);  // the full step height, also with phase_shortage
}

TEST(LimbController, EdrHoldsOnEarlyContactAndStretchesWithoutContact) {
  LimbController limb(Eigen::Vector3d(0.3, 0.4, 0.02), 0.02);
  SwingParams p;
  p.nominal = p.landing = Eigen::Vector2d(0.3, 0.4);
  p.step_height = 0.1;
  StanceMotion none;
  limb.startSwing(p);
  double u = 0.0;
  for (; u < 0.45; u += 0.005) limb.update(u, 0.01, none, false);  // into the down phase
  ASSERT_EQ(limb.phase(), LimbPhase::Down);
  const double zContact = limb.foot().z();
  for (; u < 0.6; u += 0.005) limb.update(u, 0.01, none, true);  // touched an obstacle
  EXPECT_EQ(limb.phase(), LimbPhase::Stance);
  EXPECT_NEAR(limb.foot().z(), zContact, 0.005);  // held where it touched
  EXPECT_GT(limb.edrOffset(), 0.0);
  // Missing ground: the stance leg stretches.
  LimbController hole(Eigen::Vector3d(0.3, 0.4, 0.02), 0.02);
  for (int i = 0; i < 50; ++i) hole.update(0.0, 0.01, none, false);
  EXPECT_LT(hole.foot().z(), 0.02 - 0.05);
  hole.setInhibit(false, true);
  const double z = hole.foot().z();
  hole.update(0.0, 0.01, none, false);
  EXPECT_DOUBLE_EQ(hole.foot().z(), z);  // stretching inhibited (eq. 3.10 coordinator)
}

TEST(TrajectoryFollower, TargetsAheadAndLimitsTheTurnRate) {
  TrajectoryFollower f({{0, 0}, {4, 0}, {4, 3}});
  EXPECT_NEAR(f.length(), 7.0, 1e-12);
  // On the path, heading along it: full speed, no turn.
  VelocityCommand c = f.command({1.0, 0.0}, 0.0);
  EXPECT_NEAR(c.vx, 0.1, 1e-12);
  EXPECT_NEAR(c.vrot, 0.0, 1e-12);
  EXPECT_EQ(c.vy, 0.0);
  // Facing away from the path: turn at most 10 deg/s and slow down.
  c = f.command({1.0, 0.0}, 1.5);
  EXPECT_NEAR(c.vrot, -10.0 * M_PI / 180.0, 1e-12);
  EXPECT_LT(c.vx, 0.01);
  // Near the corner the target point lies on the next segment.
  c = f.command({3.9, 0.0}, 0.0);
  EXPECT_GT(c.vrot, 0.0);
  EXPECT_FALSE(f.done());
  f.command({4.0, 2.95}, M_PI / 2);
  EXPECT_TRUE(f.done());
}

// The follower's commands are quantized on a grid that holds its limits: the top speed is
// commanded as it is (0.15 m/s on 0.02 m/s steps: steps of 0.01875), a limit that is a multiple
// of the step keeps the step, and nothing passes the limits.
TEST(TrajectoryFollower, CommandsAreQuantizedOnAGridThatHoldsTheLimits) {
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.1499, 0.02, 0.15), 0.15);  // was 0.14
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.15, 0.02, 0.15), 0.15);
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.3, 0.02, 0.15), 0.15);
  EXPECT_DOUBLE_EQ(quantizeToLimit(-0.3, 0.02, 0.15), -0.15);
  EXPECT_NEAR(quantizeToLimit(0.14, 0.02, 0.15), 0.13125, 1e-12);  // 7 steps of 0.01875
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.004, 0.02, 0.15), 0.0);
  // A multiple of the step: the grid of the step (the quadruped's 0.1 m/s, the turn rate's
  // 10 deg/s on 2 deg/s steps).
  EXPECT_NEAR(quantizeToLimit(0.0799, 0.02, 0.1), 0.08, 1e-12);
  EXPECT_NEAR(quantizeToLimit(0.0999, 0.02, 0.1), 0.1, 1e-12);
  EXPECT_NEAR(quantizeToLimit(7.1, 2.0, 10.0), 8.0, 1e-12);
  EXPECT_NEAR(quantizeToLimit(5.2 * M_PI / 180.0, 2.0 * M_PI / 180.0, 10.0 * M_PI / 180.0),
              6.0 * M_PI / 180.0, 1e-12);
  // A limit below the step: one step, the limit.
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.004, 0.02, 0.01), 0.0);
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.006, 0.02, 0.01), 0.01);
  // No step: clamped only.
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.1234, 0.0, 0.15), 0.1234);
  EXPECT_DOUBLE_EQ(quantizeToLimit(0.2, 0.0, 0.15), 0.15);
}

// The whole controller on a synthetic stand (no physics): the stop logic ends with every leg in
// stance within one cycle, and walking resumes with the leg that was due.
TEST(WalkingController, StopsWithinOneCycleAndResumesWithTheNextLeg) {
  const RobotDescription r = loadRobotDescription(resolveRobotDir("hexapod"));
  WalkingController wc(r);
  ControlInput in;
  in.joint_position = r.stand_pose;
  in.foot_force.assign(r.legs.size(), Eigen::Vector3d(0, 0, 40));
  Behavior b = wc.schema().defaults();
  b[Param::phase_shift] = 1.0;  // wave gait: one leg at a time
  b[Param::t_lift] = 0.03;
  b[Param::t_shift] = 0.1;
  b[Param::t_down] = 0.03;
  b[Param::step_length_x] = 0.1;
  wc.setBehaviorImmediately(b);
  wc.setWalking(true);
  const int periods = static_cast<int>(b[Param::t_cycle] / 0.01);
  for (int i = 0; i < periods + 37; ++i) in.joint_position = wc.update(in);
  int swinging = 0;
  for (const auto& l : wc.legs()) swinging += l.phase != LimbPhase::Stance;
  ASSERT_EQ(swinging, 1);  // mid-swing of one leg
  int swingingLeg = -1;
  for (int l = 0; l < 6; ++l) {
    if (wc.legs()[l].phase != LimbPhase::Stance) swingingLeg = l;
  }
  wc.setWalking(false);
  int waited = 0;
  while (wc.clock().running() && waited < periods) {
    in.joint_position = wc.update(in);
    ++waited;
  }
  EXPECT_LT(waited, periods);  // stopped within one cycle
  for (const auto& l : wc.legs()) EXPECT_EQ(l.phase, LimbPhase::Stance);
  // Resume: the first leg to lift is the one after the leg that was swinging at the stop.
  const auto offsets = wc.gait().offsets(1.0);
  int expected = -1;
  double best = 2.0;
  for (int l = 0; l < 6; ++l) {
    const double d = std::fmod(offsets[l] - offsets[swingingLeg] + 2.0, 1.0);
    if (d > 1e-9 && d < best) {
      best = d;
      expected = l;
    }
  }
  wc.setWalking(true);
  int first = -1;
  for (int i = 0; i < periods && first < 0; ++i) {
    in.joint_position = wc.update(in);
    for (int l = 0; l < 6; ++l) {
      if (wc.legs()[l].phase != LimbPhase::Stance) first = l;
    }
  }
  EXPECT_EQ(first, expected);
}

// The lift guard (ControllerOptions::lift_guard_s): on a synthetic quadruped stand, a lift whose
// remaining support holds the COM lifts when the gait says; with a staying leg unloaded, the
// due lift waits, clock and stance motion held, for at most lift_guard_s, then goes.
TEST(WalkingController, LiftGuardHoldsADueLiftThatWouldLeaveTheComUnsupported) {
  const RobotDescription r = loadRobotDescription(resolveRobotDir("quadruped"));
  struct FirstLift {
    int leg = -1, period = -1;
    double clock_before = 0.0;
    int held_periods = 0;
  };
  auto firstLift = [&](double guard_s, int unloaded) {
    ControllerOptions o;
    o.lift_guard_s = guard_s;
    o.lift_guard_margin = 0.02;
    WalkingController wc(r, o);
    ControlInput in;
    in.joint_position = r.stand_pose;
    in.foot_force.assign(r.legs.size(), Eigen::Vector3d(0, 0, 70));
    if (unloaded >= 0) in.foot_force[unloaded].setZero();
    Behavior b = wc.schema().defaults();
    b[Param::step_length_x] = 0.1;
    wc.setBehaviorImmediately(b);
    wc.setWalking(true);
    FirstLift f;
    for (int i = 0; i < 2000 && f.leg < 0; ++i) {
      const double before = wc.clock().clock();
      in.joint_position = wc.update(in);
      if (wc.liftHeld()) {
        ++f.held_periods;
        EXPECT_EQ(wc.clock().clock(), before) << i;  // the clock stands while held
      }
      for (int l = 0; l < static_cast<int>(r.legs.size()); ++l) {
        if (wc.legs()[l].phase != LimbPhase::Stance && f.leg < 0) {
          f.leg = l;
          f.period = i;
        }
      }
    }
    return f;
  };
  const FirstLift free = firstLift(0.0, -1);
  ASSERT_GE(free.leg, 0);
  // All feet loaded: the stability controller has the COM inside the staying triangle in time.
  const FirstLift supported = firstLift(1.0, -1);
  EXPECT_EQ(supported.leg, free.leg);
  EXPECT_EQ(supported.period, free.period);
  EXPECT_EQ(supported.held_periods, 0);
  // A staying leg without load: only two loaded feet would remain, the lift waits 1 s (100
  // periods) and then goes.
  const int staying = (free.leg + 1) % static_cast<int>(r.legs.size());
  const FirstLift held = firstLift(1.0, staying);
  EXPECT_EQ(held.leg, free.leg);
  EXPECT_EQ(held.held_periods, 100);
  EXPECT_EQ(held.period, free.period + 100);
  // Switched off, the unloaded leg changes nothing.
  const FirstLift off = firstLift(0.0, staying);
  EXPECT_EQ(off.period, free.period);
}

// The EDR's inhibition rules (eq. 3.10): for an error about one axis the corner rule is the
// thesis' per-axis rule; for a tilt about a diagonal, the legs on the tilt axis are free under
// the corner rule where the per-axis rule forbids them both to stretch and to crouch.
TEST(EdrInhibition, CornerRuleIsTheThesisRuleForOneAxisAndFreesTheDiagonal) {
  const double thr = 2.0 * M_PI / 180.0, e = 3.0 * M_PI / 180.0;
  for (int sx : {-1, 0, 1}) {
    for (int sy : {-1, 1}) {
      for (const Eigen::Vector2d& err :
           {Eigen::Vector2d(e, 0), Eigen::Vector2d(-e, 0), Eigen::Vector2d(0, e),
            Eigen::Vector2d(0, -e), Eigen::Vector2d(0.5 * thr, -0.5 * thr)}) {
        const EdrInhibition a = edrInhibition(sx, sy, err, thr, EdrInhibitionRule::Axes);
        const EdrInhibition c = edrInhibition(sx, sy, err, thr, EdrInhibitionRule::Corner);
        EXPECT_EQ(a.no_stretch, c.no_stretch) << sx << " " << sy << " " << err.transpose();
        EXPECT_EQ(a.no_crouch, c.no_crouch) << sx << " " << sy << " " << err.transpose();
      }
    }
  }
  // Tilted back and left side low by 3 deg each: the body's front-right corner is high, the
  // rear-left low, front-left and rear-right on the tilt axis.
  const Eigen::Vector2d diag(e, e);
  for (auto [sx, sy] : {std::pair{1, 1}, std::pair{-1, -1}}) {
    const EdrInhibition a = edrInhibition(sx, sy, diag, thr, EdrInhibitionRule::Axes);
    EXPECT_TRUE(a.no_stretch && a.no_crouch) << sx << " " << sy;
    const EdrInhibition c = edrInhibition(sx, sy, diag, thr, EdrInhibitionRule::Corner);
    EXPECT_FALSE(c.no_stretch || c.no_crouch) << sx << " " << sy;
  }
  const EdrInhibition high = edrInhibition(1, -1, diag, thr, EdrInhibitionRule::Corner);
  EXPECT_TRUE(high.no_stretch);
  EXPECT_FALSE(high.no_crouch);
  const EdrInhibition low = edrInhibition(-1, 1, diag, thr, EdrInhibitionRule::Corner);
  EXPECT_FALSE(low.no_stretch);
  EXPECT_TRUE(low.no_crouch);
  // The names the options and reports use, and back.
  for (EdrInhibitionRule r : {EdrInhibitionRule::Axes, EdrInhibitionRule::Corner}) {
    EdrInhibitionRule back =
        r == EdrInhibitionRule::Axes ? EdrInhibitionRule::Corner : EdrInhibitionRule::Axes;
    ASSERT_TRUE(parseEdrInhibition(edrInhibitionName(r), &back));
    EXPECT_EQ(back, r);
  }
  EdrInhibitionRule unchanged = EdrInhibitionRule::Corner;
  EXPECT_FALSE(parseEdrInhibition("Corner", &unchanged));
  EXPECT_EQ(unchanged, EdrInhibitionRule::Corner);
}
