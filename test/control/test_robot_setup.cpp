// RobotSetup (robot init's library): what it derives from a URDF alone, and the chains it refuses
// with a message naming them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "control/robot_kinematics.h"
#include "control/robot_setup.h"
#include "core/robot_description.h"

using namespace ebba;
using namespace ebba::control;

namespace {

const std::string kResources = EBBA_RESOURCE_DIR;
const std::string kData = EBBA_TEST_DATA_DIR;

}  // namespace

// The shipped quadruped's URDF: every foot at the requested stand height, the body level, the
// stand pose within the joint limits, the defaults inside the limits.
TEST(RobotSetup, StandPosePutsEveryFootAtTheStandHeight) {
  RobotDescription d = loadUrdfDescription(kResources + "/robots/quadruped/robot.urdf");
  RobotSetupOptions opt;
  opt.stand_height = 0.40;
  const RobotSetup s = setupRobot(d, opt);
  const RobotDescription& r = s.robot;
  EXPECT_DOUBLE_EQ(r.stand_height, 0.40);
  const RobotKinematics kin(r);
  const auto feet = kin.footPositions(r.stand_pose);
  ASSERT_EQ(feet.size(), 4u);
  for (size_t i = 0; i < feet.size(); ++i) {
    EXPECT_NEAR(feet[i].z(), -0.40 + kin.leg(i).footRadius(), 1e-5) << r.legs[i].name;
  }
  for (size_t a = 0; a < r.actuated.size(); ++a) {
    const JointSpec& j = r.joints[r.actuated[a]];
    EXPECT_GE(r.stand_pose[a], j.lower);
    EXPECT_LE(r.stand_pose[a], j.upper);
  }
  // Mirror symmetry: left and right feet at opposite y, front and rear at opposite x.
  EXPECT_NEAR(feet[0].y(), -feet[1].y(), 1e-6);
  EXPECT_NEAR(feet[0].x(), -feet[2].x(), 1e-6);
  for (int i = 0; i < kBehaviorSize; ++i) {
    const ParamLimits& l = s.behavior[i];
    EXPECT_LE(l.min, l.def) << paramInfo()[i].name;
    EXPECT_LE(l.def, l.max) << paramInfo()[i].name;
  }
  const ParamLimits& z = s.behavior[static_cast<int>(Param::body_shift_z)];
  EXPECT_DOUBLE_EQ(z.def, 0.40);
  EXPECT_LT(z.min, 0.40);
  EXPECT_GT(z.max, 0.40);
  const ParamLimits& bx = s.behavior[static_cast<int>(Param::step_base_x)];
  EXPECT_NEAR(bx.def, feet[0].x() - feet[2].x(), 1e-9);
}

// The written YAML loads as a robot description whose behavior schema is the derived one.
TEST(RobotSetup, YamlRoundTripsThroughTheLoader) {
  RobotDescription d = loadUrdfDescription(kResources + "/robots/hexapod/robot.urdf");
  d.name = "spider bot: v2";  // needs quoting in YAML
  const RobotSetup s = setupRobot(d);
  const std::string yaml = robotYaml(s, kResources + "/robots/hexapod/robot.urdf");
  EXPECT_NE(yaml.find("name: \"spider bot: v2\""), std::string::npos) << yaml.substr(0, 400);
  const std::string dir = ::testing::TempDir() + "/ebba_setup_roundtrip";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/robot.yaml") << yaml;
  const RobotDescription r = loadRobotDescription(dir);
  EXPECT_EQ(r.name, "spider bot: v2");
  ASSERT_EQ(r.legs.size(), 6u);
  const BehaviorSchema schema = BehaviorSchema::fromRobot(r);
  for (int i = 0; i < kBehaviorSize; ++i) {
    EXPECT_NEAR(schema.limits(i).max, s.behavior[i].max, 1e-3 * std::fabs(s.behavior[i].max) + 1e-4)
        << paramInfo()[i].name;
  }
  for (const auto& c : checkReachability(r, schema)) EXPECT_TRUE(c.ok) << c.what;
  std::filesystem::remove_all(dir);
}

// A robot with one driven arm is no walking robot: the message says what was found.
TEST(RobotSetup, TooFewLegsIsAnError) {
  const RobotDescription d = loadUrdfDescription(kData + "/robots/arm/robot.urdf");
  try {
    setupRobot(d);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("found 0 legs"), std::string::npos) << e.what();
  }
}

// A leg whose end link has no sphere to stand on is named, with what to add.
TEST(RobotSetup, LegWithoutAFootSphereIsNamed) {
  RobotDescription d = loadUrdfDescription(kResources + "/robots/quadruped/robot.urdf");
  const int foot = d.findLink("rl_foot");
  ASSERT_GE(foot, 0);
  for (auto& c : d.links[foot].collisions) c.kind = CollisionKind::Box;
  try {
    setupRobot(d);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("chain from joint 'rl_hip_abad' to link 'rl_foot'"), std::string::npos) << m;
    EXPECT_NE(m.find("no <sphere> collision"), std::string::npos) << m;
  }
}
