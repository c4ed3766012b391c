// The shipped robots: they load as specified, hold their stand pose, and simulate
// deterministically.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>

#include "core/resources.h"
#include "core/robot_description.h"
#include "sim/simulation.h"
#include "sim/track.h"

using namespace ebba;
using namespace ebba::sim;

namespace {

std::shared_ptr<const RobotDescription> robot(const std::string& name) {
  return std::make_shared<const RobotDescription>(loadRobotDescription(resolveRobotDir(name)));
}

std::shared_ptr<const TrackSpec> track(const std::string& name) {
  return std::make_shared<const TrackSpec>(loadTrack(resolveTrackFile(name)));
}

double urdfMassSum(const RobotDescription& d) {
  double m = 0.0;
  for (const auto& l : d.links) m += l.mass;
  return m;
}

}  // namespace

TEST(ShippedRobots, HexapodStructure) {
  const auto d = robot("hexapod");
  ASSERT_EQ(d->legs.size(), 6u);
  for (const auto& leg : d->legs) EXPECT_EQ(leg.joints.size(), 4u) << leg.name;
  EXPECT_EQ(d->actuated.size(), 24u);
  EXPECT_EQ(d->links.size(), 31u);  // body + 6 x (4 segments + foot)
  EXPECT_EQ(d->joints.size(), 30u);
  EXPECT_NEAR(d->totalMass(), 23.0, 1.0);  // SpaceClimber: about 23 kg
}

TEST(ShippedRobots, QuadrupedStructure) {
  const auto d = robot("quadruped");
  ASSERT_EQ(d->legs.size(), 4u);
  for (const auto& leg : d->legs) {
    EXPECT_GE(leg.joints.size(), 4u) << leg.name;
    // The last driven joint of each leg is an ankle: a pitch joint right above the foot.
    const JointSpec& ankle = d->joints[leg.joints.back()];
    EXPECT_EQ(d->links[ankle.child_link].child_joints.size(), 1u);
  }
  EXPECT_NEAR(d->stand_height, 0.4, 0.05);
}

TEST(ShippedRobots, SimulatedMassEqualsUrdfSum) {
  for (const char* name : {"hexapod", "quadruped"}) {
    const auto d = robot(name);
    Simulation s(d, track("flat"));
    EXPECT_NEAR(s.robot().totalMass(), urdfMassSum(*d), 1e-9) << name;
  }
}

// Each robot holds its stand pose on flat ground for 10 s: the servos carry the weight, the
// body neither sinks nor tilts (base height drift under 1 cm). The README's claims (Measured
// figures, standing) at their precision: height to 0.1 mm, level within 0.01 deg, penetration
// 0.5 mm (ODE's 0.5 mm surface layer plus the contact spring's few micrometres).
TEST(ShippedRobots, HoldStandPoseOnFlatFor10s) {
  const std::map<std::string, double> height{{"hexapod", 0.2176}, {"quadruped", 0.4194}};
  for (const char* name : {"hexapod", "quadruped"}) {
    const auto d = robot(name);
    Simulation s(d, track("flat"));
    s.run(0.5);  // settle onto the contacts
    const BaseState start = s.robot().groundTruth();
    ASSERT_TRUE(s.run(10.0)) << name << " diverged";
    const BaseState end = s.robot().groundTruth();
    EXPECT_LT(std::fabs(end.position.z() - start.position.z()), 0.01) << name;
    EXPECT_NEAR(end.position.z(), height.at(name), 1e-4) << name;
    EXPECT_NEAR(end.position.z(), d->stand_height, 0.005) << name;
    EXPECT_LT((end.position - start.position).head<2>().norm(), 0.01) << name;
    const Eigen::Vector3d rpy = end.rpy() * 180.0 / M_PI;
    EXPECT_LT(std::fabs(rpy.x()), 0.01) << name;  // deg
    EXPECT_LT(std::fabs(rpy.y()), 0.01) << name;
    EXPECT_FALSE(s.robot().bodyTouchesGround()) << name;
    // All feet on the ground and together they carry the weight.
    double fz = 0.0;
    for (const auto& f : s.robot().sensors().foot_force) {
      EXPECT_GT(f.z(), 1.0) << name;
      fz += f.z();
    }
    EXPECT_NEAR(fz, d->totalMass() * 9.81, 0.05 * d->totalMass() * 9.81) << name;
    EXPECT_LT(s.maxPenetration(), 0.00053) << name;
    EXPECT_GT(s.maxPenetration(), 0.0005) << name;  // resting on the surface layer
  }
}

// Same seed, same inputs: bit-identical trajectories (hash of every body state), also with
// sensor noise on; a different seed changes the sensor readings but not the physics.
TEST(ShippedRobots, SameSeedGivesBitIdenticalTrajectories) {
  auto runHash = [](uint64_t seed, double* sensed) {
    SimulationOptions opt;
    opt.seed = seed;
    Simulation s(robot("hexapod"), track("flat"), opt);
    uint64_t h = 0;
    for (int i = 0; i < 1500; ++i) {
      // A moving target so that the trajectory is not trivial.
      std::vector<double> q = s.robotDescription().stand_pose;
      q[1] += 0.2 * std::sin(i * 0.004);
      s.robot().setJointTargets(q);
      EXPECT_TRUE(s.step());
      if (i % 100 == 0) h = h * 31 + s.stateHash();
    }
    *sensed = s.robot().sensors().joint_position[1];
    return h;
  };
  double a = 0, b = 0, c = 0;
  const uint64_t h1 = runHash(7, &a);
  const uint64_t h2 = runHash(7, &b);
  const uint64_t h3 = runHash(8, &c);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(a, b);
  EXPECT_EQ(h1, h3);  // noise is in the sensors only
  EXPECT_NE(a, c);
}

TEST(ShippedRobots, ImuReadsGravityWhenStanding) {
  Simulation s(robot("quadruped"), track("flat"));
  s.run(1.0);
  const auto& imu = s.robot().sensors().imu;
  EXPECT_NEAR(imu.linear_acceleration.z(), 9.81, 0.3);
  EXPECT_LT(imu.angular_velocity.norm(), 0.05);
}

// The render snapshot carries the support polygon of the feet in contact and the projected COM.
TEST(ShippedRobots, SnapshotHasSupportPolygonAndProjectedCom) {
  Simulation s(robot("hexapod"), track("flat"));
  s.run(0.5);
  const Snapshot snap = s.snapshot();
  ASSERT_EQ(snap.support_polygon.size(), 6u);  // all six feet stand, all on the hull
  // The COM lies inside the polygon (counter-clockwise: left of every edge).
  const auto& p = snap.support_polygon;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d a = p[i], b = p[(i + 1) % p.size()];
    const double cross = (b.x() - a.x()) * (snap.com_ground.y() - a.y()) -
                         (b.y() - a.y()) * (snap.com_ground.x() - a.x());
    EXPECT_GT(cross, 0.0) << i;
  }
  EXPECT_NEAR(snap.com_ground.z(), 0.0, 0.01);
}

// The warm start of the hinges (PhysicsParams::warm_start) changes where the solver's sweeps
// start, not the solution: with the exact stepper the standing hexapod is where it is without
// it (a wrong sign, frame or missing CFM correction of the carried-over wrench moves it by
// millimetres), and at 10 quickstep sweeps it stands closer to that solution than without.
TEST(ShippedRobots, WarmStartChangesTheSweepsNotTheSolution) {
  auto stand = [](Stepper stepper, int iterations, bool warm) {
    SimulationOptions o;
    o.physics.emplace();
    o.physics->stepper = stepper;
    o.physics->iterations = iterations;
    o.physics->servo_damping = kWarmStartMaxServoDamping;
    o.physics->warm_start = warm;
    Simulation s(robot("hexapod"), track("flat"), o);
    EXPECT_TRUE(s.run(3.0));
    return s.robot().groundTruth();
  };
  const BaseState exact = stand(Stepper::Exact, 0, false);
  const BaseState exactWarm = stand(Stepper::Exact, 0, true);
  EXPECT_NEAR((exactWarm.position - exact.position).norm(), 0.0, 1e-5);
  EXPECT_NEAR(exactWarm.orientation.angularDistance(exact.orientation), 0.0, 1e-5);
  const double cold =
      std::fabs(stand(Stepper::QuickStep, 10, false).position.z() - exact.position.z());
  const double warm =
      std::fabs(stand(Stepper::QuickStep, 10, true).position.z() - exact.position.z());
  EXPECT_GT(cold, 1e-3);  // the sag of 10 cold sweeps: the legs' load never fully built up
  EXPECT_LT(warm, 0.5 * cold);
}

// Stiffer velocity loops than the one measured stable are refused, not simulated.
TEST(ShippedRobots, WarmStartNeedsTheCompliantVelocityLoop) {
  SimulationOptions o;
  o.physics.emplace();
  o.physics->warm_start = true;
  o.physics->servo_damping = 1e6;
  EXPECT_THROW(Simulation(robot("hexapod"), track("flat"), o), std::invalid_argument);
}
