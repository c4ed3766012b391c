// PerformanceEvaluator and SupportPolygon: the ten performance features of thesis 3.4 on
// synthetic, exactly consistent sensor data (feet fixed in the world, IMU matching the motion).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "adaptation/performance_evaluator.h"
#include "adaptation/support_polygon.h"
#include "control/robot_kinematics.h"
#include "core/resources.h"

namespace ebba::adaptation {
namespace {

constexpr double kG = 9.81;
constexpr double kDeg = M_PI / 180.0;

// A drive class with round numbers: I = tau / (k_t N eta) = tau / 2.5 A, no-load torque at the
// output tau_0 N = 1 N m.
DriveSpec roundDrive() {
  DriveSpec d;
  d.name = "round";
  d.electronics_w = 2.0;
  d.torque_constant_nm_per_a = 0.05;
  d.resistance_ohm = 2.0;
  d.gear_ratio = 100.0;
  d.gear_efficiency = 0.5;
  d.no_load_torque_nm = 0.01;
  return d;
}

// The central electronics and `joints` joints with roundDrive() (none: the power is the
// electronics alone, whatever the joints do).
RobotDescription powerRobot(double electronics = 35.0, int joints = 0) {
  RobotDescription d;
  d.power.electronics_w = electronics;
  d.power.drives = {roundDrive()};
  d.power.drive_of_joint.assign(static_cast<size_t>(joints), 0);
  d.legs.resize(6);
  return d;
}

Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// A body moving through a world with feet: fills a sample whose robot-frame foot positions,
// orientation, gyro and accelerometer are exactly consistent with the body's world pose.
struct SyntheticRobot {
  std::vector<Eigen::Vector3d> feet_world;  // foot sphere centres, world
  std::vector<bool> contact;
  double radius = 0.02;
  Eigen::Vector3d com_robot = Eigen::Vector3d::Zero();
  int joints = 18;

  EvaluationSample sample(double t, double dt, const Eigen::Vector3d& pos, const Eigen::Matrix3d& r,
                          const Eigen::Vector3d& omega_world,
                          const Eigen::Vector3d& acc_world = Eigen::Vector3d::Zero()) const {
    EvaluationSample s;
    s.time_s = t;
    s.dt = dt;
    s.q.assign(joints, 0.0);
    s.dq.assign(joints, 0.0);
    s.tau.assign(joints, 0.0);
    s.contact = contact;
    s.foot_radius = radius;
    for (const auto& w : feet_world) s.foot_pos.push_back(r.transpose() * (w - pos));
    s.foot_force.assign(feet_world.size(), Eigen::Vector3d::Zero());
    s.orientation = Eigen::Quaterniond(r);
    s.gyro = r.transpose() * omega_world;
    s.accel = r.transpose() * (acc_world + Eigen::Vector3d(0, 0, kG));
    s.com = com_robot;
    return s;
  }
};

// Rectangle stance: feet at (+-hx, +-hy) on the ground z = 0.
SyntheticRobot rectangle(double hx, double hy, double radius = 0.02) {
  SyntheticRobot r;
  r.radius = radius;
  for (double sx : {1.0, -1.0}) {
    for (double sy : {1.0, -1.0}) r.feet_world.emplace_back(sx * hx, sy * hy, radius);
  }
  r.contact.assign(4, true);
  return r;
}

// Regular hexagon stance of radius `rad` around the body centre.
SyntheticRobot hexagon(double rad, double radius = 0.02) {
  SyntheticRobot r;
  r.radius = radius;
  for (int i = 0; i < 6; ++i) {
    const double a = i * 60.0 * kDeg;
    r.feet_world.emplace_back(rad * std::cos(a), rad * std::sin(a), radius);
  }
  r.contact.assign(6, true);
  return r;
}

// Stands still for `seconds` at height h (10 ms period), returns the cycle's features.
PerformanceValues standStill(PerformanceEvaluator& ev, const SyntheticRobot& robot, double h,
                             double seconds = 1.0,
                             const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  const double dt = 0.01;
  for (int k = 0; k <= static_cast<int>(seconds / dt); ++k) {
    ev.add(robot.sample(k * dt, dt, {0, 0, h}, r, Eigen::Vector3d::Zero()));
  }
  return ev.finishCycle();
}

TEST(SupportPolygon, HullDropsInteriorAndCollinearPoints) {
  SupportPolygon p;
  p.build(std::vector<Eigen::Vector3d>{
      {1, 1, 0}, {-1, 1, 0}, {0, 0, 0}, {-1, -1, 0}, {1, -1, 0}, {1, 0, 0}, {0.2, 0.1, 0}});
  ASSERT_EQ(p.size(), 4);
  // Counter-clockwise: the signed area is positive.
  double area = 0.0;
  for (int i = 0; i < 4; ++i) {
    const auto& a = p.vertex(i);
    const auto& b = p.vertex((i + 1) % 4);
    area += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(area / 2.0, 4.0, 1e-12);
  EXPECT_NEAR(p.staticMargin({0.0, 0.0}), 1.0, 1e-12);
  EXPECT_NEAR(p.staticMargin({0.5, 0.2}), 0.5, 1e-12);
  EXPECT_NEAR(p.staticMargin({3.0, 0.0}), -2.0, 1e-12);
  EXPECT_NEAR(p.staticMargin({4.0, 5.0}), -5.0, 1e-12);  // nearest is the corner (1, 1)
}

TEST(SupportPolygon, DegenerateSupportHasNoPositiveMargin) {
  SupportPolygon p;
  p.build(std::vector<Eigen::Vector3d>{});
  EXPECT_TRUE(std::isnan(p.staticMargin({0, 0})));
  p.build(std::vector<Eigen::Vector3d>{{0, -1, 0}, {0, 1, 0}});  // two feet: a line
  EXPECT_EQ(p.size(), 2);
  EXPECT_NEAR(p.staticMargin({0.0, 0.0}), 0.0, 1e-12);
  EXPECT_NEAR(p.staticMargin({0.1, 0.0}), -0.1, 1e-12);
  EXPECT_LE(p.forceAngleMargin({0.1, 0.0, 0.3}, {0, 0, -1}), 0.0);
  p.build(std::vector<Eigen::Vector3d>{{0.5, 0.5, 0}, {0.5, 0.5, 0}});
  EXPECT_EQ(p.size(), 1);
  EXPECT_NEAR(p.staticMargin({0.5, 0.0}), -0.5, 1e-12);
}

TEST(PerformanceEvaluator, StandingStillRectangle) {
  PerformanceEvaluator ev(powerRobot(35.0));
  const double h = 0.22;  // body origin above the ground
  const PerformanceValues p = standStill(ev, rectangle(0.3, 0.2), h);
  EXPECT_NEAR(p.velocity_x, 0.0, 1e-9);
  EXPECT_NEAR(p.velocity_y, 0.0, 1e-9);
  EXPECT_NEAR(p.velocity_rot, 0.0, 1e-9);
  EXPECT_NEAR(p.ssm, 0.2, 0.005);  // half the shorter side
  // dsa: the COM 0.22 m above the contact points, 0.2 m from the nearest tipping axis.
  EXPECT_NEAR(p.dsa, std::atan2(0.2, h) / kDeg, 1e-6);
  EXPECT_GT(p.dsa, 0.0);
  EXPECT_NEAR(p.body_height, h, 1e-9);
  EXPECT_NEAR(p.body_width, 0.4, 1e-9);
  EXPECT_GE(p.power, 35.0);
  EXPECT_NEAR(p.power, 35.0, 1e-9);  // no torque: the electronics baseline only
  EXPECT_NEAR(p.vibration, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(p.epd)) << "epd of a robot that did not move is undefined";
  EXPECT_EQ(ev.lastCycle().samples, 101);
  EXPECT_NEAR(ev.lastCycle().duration_s, 1.01, 1e-9);
}

TEST(PerformanceEvaluator, StandingStillHexagonSsmIsTheApothem) {
  PerformanceEvaluator ev(powerRobot());
  const double h = 0.2;
  const PerformanceValues p = standStill(ev, hexagon(0.4), h);
  EXPECT_NEAR(p.ssm, 0.4 * std::cos(30.0 * kDeg), 0.005);
  EXPECT_NEAR(p.dsa, std::atan2(0.4 * std::cos(30.0 * kDeg), h) / kDeg, 1e-6);
  EXPECT_NEAR(p.body_width, 2 * 0.4 * std::sin(60.0 * kDeg), 1e-9);
}

TEST(PerformanceEvaluator, ComOutsideTheSupportPolygonTips) {
  PerformanceEvaluator ev(powerRobot());
  SyntheticRobot robot = rectangle(0.3, 0.2);
  robot.com_robot = {0.5, 0.0, 0.0};
  const PerformanceValues p = standStill(ev, robot, 0.22);
  EXPECT_LE(p.ssm, 0.0);
  EXPECT_NEAR(p.ssm, -0.2, 1e-9);
  EXPECT_LT(p.dsa, 0.0);
  EXPECT_NEAR(ev.lastCycle().ssm_min, -0.2, 1e-9);
}

TEST(PerformanceEvaluator, LiftedFeetLeaveTheSupportPolygon) {
  PerformanceEvaluator ev(powerRobot());
  SyntheticRobot robot = rectangle(0.3, 0.2);
  robot.contact = {true, false, true, true};  // front right lifted: a triangle
  robot.com_robot = {0.0, 0.0, 0.0};
  const PerformanceValues p = standStill(ev, robot, 0.22);
  // Triangle (0.3,0.2), (-0.3,0.2), (-0.3,-0.2): the diagonal passes through the origin.
  EXPECT_NEAR(p.ssm, 0.0, 1e-9);
  EXPECT_NEAR(p.body_width, 0.4, 1e-9);  // eq. 3.12 counts every foot
}

TEST(PerformanceEvaluator, TiltedBodyHeightIsAlongGravity) {
  PerformanceEvaluator ev(powerRobot());
  const double h = 0.25;
  const Eigen::Matrix3d r = rpy(5.0 * kDeg, -10.0 * kDeg, 0.7);
  const PerformanceValues p = standStill(ev, rectangle(0.3, 0.2), h, 0.5, r);
  EXPECT_NEAR(p.body_height, h, 1e-9);
  EXPECT_NEAR(p.ssm, 0.2, 1e-9);  // the COM at the origin still projects to the centre
  EXPECT_NEAR(p.velocity_x, 0.0, 1e-9);
}

TEST(PerformanceEvaluator, ForwardAccelerationReducesTheRearAngle) {
  PerformanceEvaluator ev(powerRobot());
  const SyntheticRobot robot = rectangle(0.3, 0.2);
  const double h = 0.22, a = 4.0;
  for (int k = 0; k < 10; ++k) {
    ev.add(robot.sample(k * 0.01, 0.01, {0, 0, h}, Eigen::Matrix3d::Identity(),
                        Eigen::Vector3d::Zero(), {a, 0, 0}));
  }
  const PerformanceValues p = ev.finishCycle();
  // Net force m (g - a) leans back by atan(a / g); the rear axis is atan(0.3 / h) from vertical.
  EXPECT_NEAR(p.dsa, (std::atan2(0.3, h) - std::atan2(a, kG)) / kDeg, 1e-6);
  EXPECT_NEAR(p.ssm, 0.2, 1e-9);  // the static margin ignores dynamics
}

// Hexapod tripod walk: the body moves at `v_body` (body frame) while turning at `yaw_rate`;
// each tripod stands for half a cycle (0.5 s) plus 50 ms of double support and is fixed in the
// world while in contact; a swinging foot moves with the body (it must not disturb the
// odometry). finishCycle() every `cycle_s`; returns the features of every cycle.
std::vector<PerformanceValues> tripodWalk(PerformanceEvaluator& ev, double v_body, double yaw_rate,
                                          double yaw0, double seconds,
                                          const Eigen::Vector3d& tilt_rp = {0, 0, 0},
                                          double cycle_s = 0.0) {
  const double dt = 0.01, h = 0.2, t_half = 0.5, overlap = 0.05;
  SyntheticRobot robot = hexagon(0.4);
  std::vector<Eigen::Vector3d> feet_body = robot.feet_world;  // relative to the body
  for (auto& f : feet_body) f.z() -= h;
  Eigen::Vector3d pos(1.0, -2.0, h);
  double yaw = yaw0;
  for (int i = 0; i < 6; ++i) robot.feet_world[i] = pos + rpy(0, 0, yaw) * feet_body[i];
  const int steps = static_cast<int>(std::lround(seconds / dt));
  const int per_cycle = cycle_s > 0.0 ? static_cast<int>(std::lround(cycle_s / dt)) : steps;
  std::vector<PerformanceValues> cycles;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    const int half = static_cast<int>(std::floor(t / t_half + 1e-9));
    const bool double_support = half > 0 && t - half * t_half < overlap - 1e-9;
    const Eigen::Matrix3d r_yaw = rpy(0, 0, yaw);
    const Eigen::Matrix3d r = r_yaw * rpy(tilt_rp.x(), tilt_rp.y(), 0);
    for (int i = 0; i < 6; ++i) {
      robot.contact[i] = (i % 2) == half % 2 || double_support;
      if (!robot.contact[i]) robot.feet_world[i] = pos + r_yaw * feet_body[i];
    }
    ev.add(robot.sample(t, dt, pos, r, {0, 0, yaw_rate}));
    if (k > 0 && k % per_cycle == 0) cycles.push_back(ev.finishCycle());
    pos += r_yaw * Eigen::Vector3d(v_body, 0, 0) * dt;
    yaw += yaw_rate * dt;
  }
  return cycles;
}

TEST(PerformanceEvaluator, OdometryOfAStraightTripodWalk) {
  PerformanceEvaluator ev(powerRobot());
  const PerformanceValues p = tripodWalk(ev, 0.1, 0.0, 30.0 * kDeg, 2.0).back();
  EXPECT_NEAR(p.velocity_x, 0.1, 0.01 * 0.1);
  EXPECT_NEAR(p.velocity_y, 0.0, 1e-9);
  EXPECT_NEAR(p.velocity_rot, 0.0, 1e-9);
  EXPECT_EQ(ev.lastCycle().odometry_steps, 200);
  // epd: power * time / distance (the arc length of a straight walk is the distance).
  EXPECT_NEAR(ev.lastCycle().arc_length_m, 0.2, 1e-9);
  EXPECT_NEAR(p.epd, 35.0 * 2.01 / 3600.0 / 0.2, 1e-9);
}

TEST(PerformanceEvaluator, OdometryOnAnInclinedBody) {
  PerformanceEvaluator ev(powerRobot());
  const PerformanceValues p =
      tripodWalk(ev, 0.1, 0.0, -1.0, 2.0, {4.0 * kDeg, -12.0 * kDeg, 0}).back();
  EXPECT_NEAR(p.velocity_x, 0.1, 1e-9);
  EXPECT_NEAR(p.velocity_y, 0.0, 1e-9);
}

TEST(PerformanceEvaluator, OdometryOfAWalkingTurn) {
  PerformanceEvaluator ev(powerRobot());
  const PerformanceValues p = tripodWalk(ev, 0.1, 5.0 * kDeg, 0.3, 2.0).back();
  EXPECT_NEAR(p.velocity_rot, 5.0, 0.05);
  EXPECT_NEAR(p.velocity_x, 0.1, 0.01 * 0.1);
  EXPECT_NEAR(p.velocity_y, 0.0, 0.002);
}

TEST(PerformanceEvaluator, TurnOnTheSpotHasAFiniteEpd) {
  PerformanceEvaluator ev(powerRobot());
  const double rate = -10.0 * kDeg;
  const PerformanceValues p = tripodWalk(ev, 0.0, rate, 0.0, 2.0).back();
  EXPECT_NEAR(p.velocity_rot, -10.0, 1e-6);
  EXPECT_NEAR(p.velocity_x, 0.0, 1e-9);
  ASSERT_TRUE(std::isfinite(p.epd));
  // Every stance foot moves by its radius (0.4 m) times the heading change.
  const double arc = 0.4 * std::abs(rate) * 2.0;
  EXPECT_NEAR(ev.lastCycle().arc_length_m, arc, 1e-4);
  EXPECT_NEAR(p.epd, 35.0 * 2.01 / 3600.0 / arc, 1e-3 * p.epd);
}

TEST(PerformanceEvaluator, CyclesSplitTheWalkWithoutLosingASample) {
  PerformanceEvaluator ev(powerRobot());
  const auto cycles = tripodWalk(ev, 0.1, 0.0, 0.0, 2.0, {0, 0, 0}, 1.0);
  ASSERT_EQ(cycles.size(), 2u);
  for (const auto& p : cycles) EXPECT_NEAR(p.velocity_x, 0.1, 1e-9);
  // The second cycle's first odometry step pairs with the first cycle's last sample.
  EXPECT_EQ(ev.lastCycle().samples, 100);
  EXPECT_EQ(ev.lastCycle().odometry_steps, 100);
  EXPECT_NEAR(ev.lastCycle().dx, 0.1, 1e-9);
  ev.reset();
  const PerformanceValues empty = ev.finishCycle();
  EXPECT_TRUE(std::isnan(empty.velocity_x));
  EXPECT_TRUE(std::isnan(empty.power));
}

TEST(PerformanceEvaluator, CurrentIsTheLastStep) {
  PerformanceEvaluator ev(powerRobot());
  SyntheticRobot robot = hexagon(0.4);
  const Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  ev.add(robot.sample(0.0, 0.01, {0, 0, 0.2}, r, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(std::isnan(ev.current().velocity_x));  // no previous sample yet
  ev.add(robot.sample(0.01, 0.01, {0.002, 0.001, 0.2}, r, Eigen::Vector3d::Zero()));
  EXPECT_NEAR(ev.current().velocity_x, 0.2, 1e-9);
  EXPECT_NEAR(ev.current().velocity_y, 0.1, 1e-9);
  EXPECT_NEAR(ev.cycleSoFar().velocity_x, 0.2, 1e-9);
  EXPECT_NEAR(ev.current().epd, 35.0 * 0.01 / 3600.0 / std::hypot(0.002, 0.001), 1e-9);
}

TEST(PerformanceEvaluator, VibrationOfAnOscillatingBody) {
  const SyntheticRobot robot = hexagon(0.4);
  auto run = [&](double amplitude, bool desired) {
    PerformanceEvaluator ev(powerRobot());
    for (int k = 0; k < 200; ++k) {
      const double t = k * 0.01;
      const double w = 2.0 * M_PI * 2.0;  // 2 Hz rocking about x and y
      const Eigen::Vector3d omega(amplitude * std::sin(w * t), amplitude * std::cos(w * t), 0.0);
      EvaluationSample s = robot.sample(t, 0.01, {0, 0, 0.2}, Eigen::Matrix3d::Identity(), omega);
      if (desired) s.desired_body_rate = s.gyro;
      ev.add(s);
    }
    return ev.finishCycle().vibration;
  };
  EXPECT_NEAR(run(0.0, false), 0.0, 1e-15);
  // |omega_xy|^2 = amplitude^2 at every instant.
  EXPECT_NEAR(run(0.3, false), 0.09, 1e-9);
  EXPECT_GT(run(0.3, false), run(0.1, false));
  EXPECT_NEAR(run(0.3, true), 0.0, 1e-15);  // a commanded body rotation is not vibration
}

// Each term of eq. 3.14's model against a hand computation, with two drive classes.
TEST(PerformanceEvaluator, PowerModelTermsByHand) {
  RobotDescription robot = powerRobot(35.0, 5);
  DriveSpec b;  // I = tau / (0.1 * 50 * 0.8) = tau / 4 A, tau_0 N = 0.02 * 50 = 1 N m
  b.name = "b";
  b.electronics_w = 1.0;
  b.torque_constant_nm_per_a = 0.1;
  b.resistance_ohm = 1.0;
  b.gear_ratio = 50.0;
  b.gear_efficiency = 0.8;
  b.no_load_torque_nm = 0.02;
  robot.power.drives.push_back(b);
  robot.power.drive_of_joint = {0, 0, 1, 1, -1};  // the last joint has no drive
  const PerformanceEvaluator ev(robot);
  EvaluationSample s;
  s.tau = {5.0, -5.0, 8.0, 0.0, 100.0};
  s.dq = {2.0, 2.0, 0.0, -3.0, 1.0};
  const PowerTerms t = ev.powerTerms(s);
  EXPECT_NEAR(t.electronics_w, 35.0, 1e-12);
  EXPECT_NEAR(t.drive_electronics_w, 2.0 + 2.0 + 1.0 + 1.0, 1e-12);
  // Joint 0 works: 5 N m * 2 rad/s through eta 0.5; joint 1 brakes and draws nothing for it.
  EXPECT_NEAR(t.mechanical_w, 10.0 / 0.5, 1e-12);
  // I^2 R: joints 0 and 1 (2 A, 2 ohm) 8 W each, joint 2 (2 A, 1 ohm) 4 W, holding at rest.
  EXPECT_NEAR(t.copper_w, 8.0 + 8.0 + 4.0, 1e-12);
  // tau_0 N |dq|: 1 N m * 2, 1 N m * 2, 0, 1 N m * 3.
  EXPECT_NEAR(t.friction_w, 2.0 + 2.0 + 0.0 + 3.0, 1e-12);
  EXPECT_NEAR(ev.power(s), 35.0 + 6.0 + 20.0 + 20.0 + 7.0, 1e-12);
  // A torque without a velocity reading costs the electronics and copper losses only.
  s.dq.resize(1);
  const PowerTerms u = ev.powerTerms(s);
  EXPECT_NEAR(u.mechanical_w, 20.0, 1e-12);
  EXPECT_NEAR(u.friction_w, 2.0, 1e-12);
  EXPECT_NEAR(u.copper_w, 20.0, 1e-12);
  // A robot without a power model spends nothing.
  EXPECT_EQ(PerformanceEvaluator(RobotDescription{}).power(s), 0.0);
}

TEST(PerformanceEvaluator, PowerGrowsWithTorqueAndIsATimeWeightedMean) {
  PerformanceEvaluator ev(powerRobot(35.0, 3));
  EvaluationSample s;
  double last = 0.0;
  for (double tau : {0.0, 1.0, 2.0, 4.0, 8.0}) {
    s.tau.assign(3, tau);
    s.dq.assign(3, 0.0);
    const double p = ev.power(s);
    EXPECT_GE(p, 35.0 + 3 * 2.0);
    EXPECT_GT(p, last);
    last = p;
  }
  // The cycle's power is the time-weighted mean: 2 s at rest, then 6 s holding 10 N m (I = 4 A,
  // copper 32 W) on one joint.
  SyntheticRobot robot = hexagon(0.4);
  robot.joints = 1;
  PerformanceEvaluator one(powerRobot(35.0, 1));
  for (int k = 0; k < 4; ++k) {
    EvaluationSample t =
        robot.sample(k, 1.0, {0, 0, 0.2}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
    t.dt = k < 2 ? 1.0 : 3.0;
    t.tau = {k < 2 ? 0.0 : 10.0};
    one.add(t);
  }
  EXPECT_NEAR(one.finishCycle().power, 35.0 + 2.0 + 32.0 * 6.0 / 8.0, 1e-9);
}

// The shipped robots' models: every driven joint has a drive, and standing costs more than the
// electronics (holding the body costs copper losses).
TEST(PerformanceEvaluator, ShippedRobotsHaveADrivePerJoint) {
  for (const char* name : {"hexapod", "quadruped"}) {
    const RobotDescription robot = loadRobotDescription(resolveRobotDir(name));
    ASSERT_EQ(robot.power.drive_of_joint.size(), robot.actuated.size()) << name;
    for (int d : robot.power.drive_of_joint) EXPECT_GE(d, 0) << name;
    ASSERT_TRUE(robot.scoring.efficiency_wh_per_m.has_value()) << name;
  }
}

TEST(PerformanceEvaluator, HexapodStandPoseFromKinematics) {
  const RobotDescription robot = loadRobotDescription(resolveRobotDir("hexapod"));
  const control::RobotKinematics kin(robot);
  EvaluationSample s;
  s.q = robot.stand_pose;
  s.dq.assign(s.q.size(), 0.0);
  s.tau.assign(s.q.size(), 1.0);
  fillKinematics(kin, s);
  ASSERT_EQ(static_cast<int>(s.foot_pos.size()), kin.legCount());
  s.contact.assign(s.foot_pos.size(), true);
  s.accel = {0, 0, kG};
  PerformanceEvaluator ev(robot);
  ev.add(s);
  const PerformanceValues p = ev.finishCycle();
  double lo = 1e9, hi = -1e9, z = 0.0;
  for (const auto& f : s.foot_pos) {
    lo = std::min(lo, f.y());
    hi = std::max(hi, f.y());
    z += f.z();
  }
  z /= static_cast<double>(s.foot_pos.size());
  EXPECT_NEAR(p.body_width, hi - lo, 1e-12);
  EXPECT_NEAR(p.body_height, -z + s.foot_radius, 1e-12);
  EXPECT_NEAR(p.body_height, robot.stand_height, 0.03);  // the YAML's stand height
  EXPECT_GT(p.ssm, 0.05);
  EXPECT_GT(p.dsa, 0.0);
  EXPECT_GT(p.power, robot.power.electronics_w);  // plus the joints' electronics and copper
}

TEST(EvaluationSample, ContactFromTheSupportingForceAlongWorldUp) {
  EvaluationSample s;
  // A body rolled by 30 deg: the ground's push along world up is seen tilted in the robot frame.
  const Eigen::Matrix3d r = rpy(30.0 * kDeg, 0.0, 0.0);
  s.orientation = Eigen::Quaterniond(r);
  s.foot_force = {r.transpose() * Eigen::Vector3d(0, 0, 40.0),
                  r.transpose() * Eigen::Vector3d(5.0, 0, 8.0),
                  r.transpose() * Eigen::Vector3d(0, 0, -40.0)};
  fillContactFromForce(10.0, s);
  ASSERT_EQ(s.contact.size(), 3u);
  EXPECT_TRUE(s.contact[0]);
  EXPECT_FALSE(s.contact[1]);  // 8 N up is below the threshold
  EXPECT_FALSE(s.contact[2]);  // pulling is no support
}

}  // namespace
}  // namespace ebba::adaptation
