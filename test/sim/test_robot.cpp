#include <gtest/gtest.h>

#include <cmath>

#include "core/input_error.h"
#include "core/robot_description.h"
#include "sim/robot.h"
#include "sim/world.h"

using namespace ebba;
using namespace ebba::sim;

namespace {
const std::string kArm = std::string(EBBA_TEST_DATA_DIR) + "/robots/arm";

void addGround(World& w) {
  dGeomID plane = dCreatePlane(w.terrainSpace(), 0, 0, 1, 0);
  w.registerGeom(plane, GeomInfo{});
}
}  // namespace

TEST(RobotDescription, ArmLoadsWithMergedFootAndCapsule) {
  const RobotDescription d = loadRobotDescription(kArm);
  EXPECT_EQ(d.links.size(), 3u);
  EXPECT_EQ(d.joints.size(), 2u);
  ASSERT_EQ(d.actuated.size(), 1u);
  EXPECT_NEAR(d.totalMass(), 20.6, 1e-12);
  ASSERT_EQ(d.legs.size(), 1u);
  EXPECT_EQ(d.links[d.legs[0].foot_link].name, "foot");
  EXPECT_EQ(d.links[1].collisions.at(0).kind, CollisionKind::Capsule);
  // Forward kinematics: the foot at 0.3 m from the shoulder, rotated by the joint angle about y.
  const auto p = d.linkPoses({0.5});
  const Eigen::Vector3d foot = p[d.legs[0].foot_link].translation();
  EXPECT_NEAR(foot.x(), 0.25 + 0.3 * std::cos(0.5), 1e-12);
  EXPECT_NEAR(foot.z(), 0.3 - 0.3 * std::sin(0.5), 1e-12);
}

TEST(Robot, MassAndBodiesMatchTheDescription) {
  const RobotDescription d = loadRobotDescription(kArm);
  World w;
  Robot r(w, d, 0, 1);
  EXPECT_EQ(r.bodyCount(), 2);  // the foot is merged into the arm
  EXPECT_NEAR(r.totalMass(), d.totalMass(), 1e-9);
}

// A position servo reaches a step target within its speed limit and holds it under gravity.
TEST(Robot, ServoTracksStepTarget) {
  const RobotDescription d = loadRobotDescription(kArm);
  World w;
  addGround(w);
  Robot r(w, d, 0, 1);
  r.setPose(Eigen::Isometry3d::Identity(), {0.0});
  r.setJointTargets({0.8});
  double maxRate = 0.0;
  for (int i = 0; i < 1000; ++i) {
    r.applyServos();
    ASSERT_TRUE(w.step());
    r.updateSensors(w);
    maxRate = std::max(maxRate, std::fabs(r.sensors().joint_velocity[0]));
    if (i == 100) {
      // 0.1 s at most 3 rad/s: cannot be there yet.
      EXPECT_LT(r.sensors().joint_position[0], 0.31);
    }
  }
  EXPECT_NEAR(r.sensors().joint_position[0], 0.8, 0.005);
  // The drive's speed limit, exceeded only by what the load does against the compliant
  // velocity loop (gravity torque / servo_damping, and its transient).
  EXPECT_LE(maxRate, 3.0 * 1.04);
  // Holding the arm (0.5 kg at 0.15 m, 0.1 kg at 0.3 m) against gravity at 0.8 rad: the
  // sensed drive torque equals the static gravity torque.
  const double expected = 9.81 * (0.5 * 0.15 + 0.1 * 0.3) * std::cos(0.8);
  EXPECT_NEAR(std::fabs(r.sensors().joint_torque[0]), expected, 0.03 * expected);
  // Pitch-down of the arm (positive angle about +y) needs a negative (lifting) torque.
  EXPECT_LT(r.sensors().joint_torque[0], 0.0);
}

// Below the speed limit the servo is the first-order lag dq/dt = g (q* - q): q(t) = q* (1 -
// exp(-g t)) at every physics step (forward Euler of old is 1.1 % of the target off at 2 ms). The
// exact stepper solves the motor row fully, so that only the servo law is measured.
TEST(Robot, ServoResponseDoesNotDependOnTheStep) {
  const RobotDescription d = loadRobotDescription(kArm);
  // A small step target: the arm reaches the commanded rate within the first physics step even
  // at 0.25 ms (inertia 0.024 kg m^2 x 0.2 rad/s / 0.25 ms = 19 N m, below the 30 N m effort).
  const double g = d.servo.position_gain, target = 0.005, t = 0.05;
  for (const double step : {0.00025, 0.0005, 0.001, 0.002}) {
    PhysicsParams p;
    p.step_s = step;
    p.stepper = Stepper::Exact;
    // A rigid velocity loop: the compliant default adds the gravity load's velocity error
    // (torque / servo_damping), which is not the position law under test.
    p.servo_damping = 1e6;
    World w(p);
    addGround(w);
    Robot r(w, d, 0, 1);
    r.setPose(Eigen::Isometry3d::Identity(), {0.0});
    r.setJointTargets({target});
    const int n = static_cast<int>(std::lround(t / step));
    for (int i = 0; i < n; ++i) {
      r.applyServos();
      ASSERT_TRUE(w.step());
    }
    const double q = r.trueJointPositions()[0];
    EXPECT_NEAR(q, target * (1.0 - std::exp(-g * t)), 0.002 * target) << "step " << step;
  }
}

TEST(Robot, TargetsAreClampedToJointLimits) {
  const RobotDescription d = loadRobotDescription(kArm);
  World w;
  Robot r(w, d, 0, 1);
  r.setJointTargets({5.0});
  EXPECT_DOUBLE_EQ(r.jointTargets()[0], 2.0);
  r.setJointTargets({std::nan("")});
  EXPECT_DOUBLE_EQ(r.jointTargets()[0], 2.0);
}

TEST(Robot, ForwardKinematicsMatchesSimulatedLinks) {
  const RobotDescription d = loadRobotDescription(kArm);
  World w;
  Robot r(w, d, 0, 1);
  r.setPose(Eigen::Isometry3d::Identity(), {0.6});
  std::vector<Shape> shapes;
  r.appendShapes(shapes);
  // The foot sphere is the last geometry.
  const Eigen::Vector3d foot = d.linkPoses({0.6})[d.legs[0].foot_link].translation();
  EXPECT_LT((shapes.back().position - foot).norm(), 1e-9);
  EXPECT_NEAR(r.trueJointPositions()[0], 0.6, 1e-9);
}
