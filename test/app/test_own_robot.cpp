// Bring your own robot: public URDFs of real legged robots, as published in their ROS
// description packages (test/sim/data/robots/public), are set up by `ebba robot init`'s library
// alone, stand still and walk at the commanded velocity of eq. 3.9 without a fall.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/station/station.h"
#include "app/station/walk_stats.h"
#include "control/robot_setup.h"
#include "control/velocity_helper.h"
#include "core/resources.h"
#include "core/robot_description.h"

using namespace ebba;
using namespace ebba::app;
namespace fs = std::filesystem;

namespace {

const std::string kPublic = std::string(EBBA_TEST_DATA_DIR) + "/robots/public/";

struct PublicRobot {
  const char* name;
  const char* urdf;               // below kPublic
  std::vector<std::string> legs;  // the legs robot init must find, front to rear, left first
};

void PrintTo(const PublicRobot& r, std::ostream* os) {
  *os << r.name;
}

const std::vector<std::string> kFourLegs = {"fl", "fr", "rl", "rr"};
const std::vector<std::string> kSixLegs = {"fl", "fr", "ml", "mr", "rl", "rr"};

const PublicRobot kRobots[] = {
    {"go1", "go1_description/urdf/go1.urdf", kFourLegs},
    {"a1", "a1_description/urdf/a1.urdf", kFourLegs},
    {"anymal_b", "anymal_b_simple_description/urdf/anymal.urdf", kFourLegs},
    {"pexod", "pexod_description/urdf/pexod.urdf", kSixLegs},
};

// A robot folder made of the URDF by robot init's library, in a fresh temporary folder.
std::string initRobot(const std::string& name, const std::string& urdf) {
  const fs::path dir =
      fs::temp_directory_path() / ("ebba_own_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  RobotDescription d = loadUrdfDescription(urdf);
  d.name = name;
  const control::RobotSetup setup = control::setupRobot(d);
  std::ofstream(dir / "robot.yaml") << control::robotYaml(setup, fs::absolute(urdf));
  return dir.string();
}

class OwnRobot : public ::testing::TestWithParam<PublicRobot> {
 protected:
  void SetUp() override { dir_ = initRobot(GetParam().name, kPublic + GetParam().urdf); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
};

}  // namespace

// robot init finds the legs (four or six) front to rear, left before right, with a stand pose
// whose feet lie in that order, and every reachability check of `robot check` passes.
TEST_P(OwnRobot, InitFindsTheLegsAndPassesTheChecks) {
  const RobotDescription r = loadRobotDescription(dir_);
  const std::vector<std::string>& names = GetParam().legs;
  ASSERT_EQ(r.legs.size(), names.size());
  const control::RobotKinematics kin(r);
  const auto feet = kin.footPositions(r.stand_pose);
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(r.legs[i].name, names[i]);
    EXPECT_EQ(r.legs[i].joints.size(), 3u);
    if (names[i][0] == 'f') {
      EXPECT_GT(feet[i].x(), 0.0) << r.legs[i].name;
    }
    if (names[i][0] == 'r') {
      EXPECT_LT(feet[i].x(), 0.0) << r.legs[i].name;
    }
    EXPECT_EQ(feet[i].y() > 0.0, names[i][1] == 'l') << r.legs[i].name;
    // Each row's feet ahead of the next row's.
    if (i >= 2) {
      EXPECT_GT(feet[i - 2].x(), feet[i].x()) << r.legs[i].name;
    }
  }
  for (const auto& c : control::checkReachability(r, control::BehaviorSchema::fromRobot(r))) {
    EXPECT_TRUE(c.ok) << c.what << ": leg " << c.worst_leg << " misses by " << c.worst_error_m;
  }
}

// Standing 5 s on flat ground: the body neither sinks nor tips.
TEST_P(OwnRobot, StandsFiveSecondsWithoutSinkingOrTipping) {
  Station st(loadScenario(dir_, "flat"));
  const double height = st.scenario().robot->stand_height;
  st.run(0.5);
  const double z0 = st.status().base.position.z();
  st.run(4.5);
  const auto& s = st.status();
  EXPECT_EQ(s.falls, 0);
  EXPECT_NEAR(s.base.position.z(), z0, 0.005);
  EXPECT_NEAR(s.base.position.z(), height, 0.02);
  const Eigen::Vector3d rpy = s.base.rpy() * 180.0 / M_PI;
  EXPECT_LT(std::fabs(rpy.x()), 1.0);
  EXPECT_LT(std::fabs(rpy.y()), 1.0);
}

// Walking forward at 0.05 m/s with robot init's defaults: within 20 % of eq. 3.9, no fall.
TEST_P(OwnRobot, WalksAtTheCommandedVelocity) {
  Station st(loadScenario(dir_, "flat"));
  const control::VelocityCommand v{0.05, 0.0, 0.0};
  st.setVelocity(v);
  WalkStats stats(st, false);
  for (int i = 0; i < 25000; ++i) {
    ASSERT_TRUE(st.step());
    if (i % st.controlEvery() == 0) stats.sample(st);
  }
  const control::VelocityCommand theo =
      control::theoreticalVelocity(st.controller().appliedBehavior());
  EXPECT_NEAR(theo.vx, 0.05, 1e-9);
  EXPECT_EQ(st.status().falls, 0);
  EXPECT_NEAR(stats.meanVelocity().x(), theo.vx, 0.2 * theo.vx);
  EXPECT_LT(std::fabs(stats.meanVelocity().y()), 0.02);
}

INSTANTIATE_TEST_SUITE_P(PublicUrdfs, OwnRobot, ::testing::ValuesIn(kRobots),
                         [](const ::testing::TestParamInfo<PublicRobot>& i) {
                           return std::string(i.param.name);
                         });

// Six legs: robot init of the shipped hexapod's URDF alone finds the three rows (fl, fr, ml, mr,
// rl, rr), chooses the tripod and walks at the commanded velocity.
TEST(OwnRobotHexapod, InitFromTheUrdfAloneWalksTheTripod) {
  const std::string dir = initRobot("hexapod_init", resourceRoot() + "/robots/hexapod/robot.urdf");
  const RobotDescription r = loadRobotDescription(dir);
  const std::vector<std::string> names = {"fl", "fr", "ml", "mr", "rl", "rr"};
  ASSERT_EQ(r.legs.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(r.legs[i].name, names[i]);
  const control::BehaviorSchema schema = control::BehaviorSchema::fromRobot(r);
  EXPECT_EQ(schema.limits(control::Param::phase_shift).def, 0.0);
  Station st(loadScenario(dir, "flat"));
  st.setVelocity({0.05, 0.0, 0.0});
  WalkStats stats(st, false);
  for (int i = 0; i < 20000; ++i) {
    ASSERT_TRUE(st.step());
    if (i % st.controlEvery() == 0) stats.sample(st);
  }
  EXPECT_EQ(st.status().falls, 0);
  EXPECT_NEAR(stats.meanVelocity().x(), 0.05, 0.2 * 0.05);
  fs::remove_all(dir);
}
