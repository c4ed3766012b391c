// Stability controller (thesis 3.3.3): the feedback on the COM projected along gravity shifts the
// body uphill on an incline, by the COM height times the tangent of the slope, and not at all on
// level ground.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

#include "control/posture_controller.h"

namespace ebba::control {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Six feet of a hexapod-like stance, 0.2 m under the robot frame whose COM is at its origin.
std::vector<Eigen::Vector3d> stance() {
  std::vector<Eigen::Vector3d> f;
  for (double x : {0.35, 0.0, -0.35}) {
    for (double y : {0.41, -0.41}) f.emplace_back(x, y, -0.2);
  }
  return f;
}

// Gravity in the frame of a robot that stands parallel to a ground plane tilted by pitch
// (positive: nose down, the terrain falling ahead) and roll (positive: left side up).
Eigen::Vector3d gravityInRobot(double roll, double pitch) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
  return q.conjugate() * Eigen::Vector3d(0.0, 0.0, -1.0);
}

// Runs the loop for `seconds` at 100 Hz.
Eigen::Vector2d settle(PostureController& pc, const Eigen::Vector3d& gravity, double seconds,
                       double rate = 1.0, double max_shift = 0.2,
                       const std::vector<Eigen::Vector3d>& feet = stance()) {
  const int steps = static_cast<int>(std::lround(seconds / 0.01));
  for (int i = 0; i < steps; ++i) {
    pc.updateGravity(0.01, rate, max_shift, Eigen::Vector3d::Zero(), feet, gravity,
                     Eigen::Matrix3d::Identity());
  }
  return pc.gravityOffset();
}

PostureController makeController() {
  return PostureController(stance(), 0.7, 0.82);
}

TEST(StabilityController, LevelGroundNeedsNoGravityShift) {
  PostureController pc = makeController();
  const Eigen::Vector2d o = settle(pc, gravityInRobot(0.0, 0.0), 5.0);
  EXPECT_NEAR(o.norm(), 0.0, 1e-12);
  // A tilt of 2 deg is walking noise on level ground: no shift either.
  PostureController rocking = makeController();
  EXPECT_NEAR(settle(rocking, gravityInRobot(1.0 * kDeg, -2.0 * kDeg), 5.0).norm(), 0.0, 1e-12);
  // From 3 to 6 deg the shift is phased in: at 4.5 deg half of h tan(4.5 deg).
  PostureController gentle = makeController();
  EXPECT_NEAR(settle(gentle, gravityInRobot(0.0, -4.5 * kDeg), 10.0).x(),
              0.5 * 0.2 * std::tan(4.5 * kDeg), 1e-4);
}

TEST(StabilityController, OnAnInclineTheBodyShiftsUphill) {
  // Nose up on a 20 deg ramp (negative pitch): the ramp rises ahead (+x); the COM, 0.2 m above
  // the support plane, projects 0.2 tan 20 = 7.3 cm downhill along gravity.
  PostureController up = makeController();
  const Eigen::Vector2d o = settle(up, gravityInRobot(0.0, -20.0 * kDeg), 8.0);
  EXPECT_NEAR(o.x(), 0.2 * std::tan(20.0 * kDeg), 1e-3);
  EXPECT_NEAR(o.y(), 0.0, 1e-9);
  EXPECT_NEAR(up.gravityError().x(), -0.2 * std::tan(20.0 * kDeg), 1e-9);
  // Walking down the same ramp: the shift is backwards, again uphill.
  PostureController down = makeController();
  EXPECT_NEAR(settle(down, gravityInRobot(0.0, 20.0 * kDeg), 8.0).x(), -0.2 * std::tan(20.0 * kDeg),
              1e-3);
  // Across a slope rising to the left (left side up, positive roll): the shift is to the left.
  PostureController side = makeController();
  const Eigen::Vector2d s = settle(side, gravityInRobot(10.0 * kDeg, 0.0), 8.0);
  EXPECT_NEAR(s.y(), 0.2 * std::tan(10.0 * kDeg), 1e-3);
  EXPECT_NEAR(s.x(), 0.0, 1e-9);
}

TEST(StabilityController, GravityShiftIsSmoothLimitedAndHoldsWithoutAPlane) {
  PostureController pc = makeController();
  const Eigen::Vector3d g = gravityInRobot(0.0, -35.0 * kDeg);
  // First order at 1/s: after one time constant about 63 % of the way.
  const double full = 0.2 * std::tan(35.0 * kDeg);
  EXPECT_NEAR(settle(pc, g, 1.0).x(), (1.0 - std::exp(-1.0)) * full, 0.01);
  // Limited to max_shift.
  EXPECT_NEAR(settle(pc, g, 10.0, 1.0, 0.1).norm(), 0.1, 1e-9);
  // Two feet in contact span no plane: the offset holds.
  const std::vector<Eigen::Vector3d> all = stance();
  const std::vector<Eigen::Vector3d> two(all.begin(), all.begin() + 2);
  const Eigen::Vector2d before = pc.gravityOffset();
  EXPECT_EQ(settle(pc, gravityInRobot(0.0, 0.0), 2.0, 1.0, 0.1, two), before);
  // The stability reset clears it.
  pc.resetStability();
  EXPECT_EQ(pc.gravityOffset(), Eigen::Vector2d::Zero());
}

TEST(StabilityController, RobotPoseMovesTheComByTheGravityShift) {
  PostureController pc = makeController();
  Behavior b = BehaviorSchema().defaults();
  const Eigen::Isometry3d level = pc.robotPose(b, Eigen::Vector3d::Zero());
  settle(pc, gravityInRobot(0.0, -20.0 * kDeg), 8.0);
  const Eigen::Isometry3d shifted = pc.robotPose(b, Eigen::Vector3d::Zero());
  EXPECT_NEAR((shifted.translation() - level.translation()).x(), pc.gravityOffset().x(), 1e-12);
  EXPECT_GT(pc.gravityOffset().x(), 0.05);
}

}  // namespace
}  // namespace ebba::control
