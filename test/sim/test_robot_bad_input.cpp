// Bad robot input: every case gives an InputError naming the file and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"

using namespace ebba;
namespace fs = std::filesystem;

namespace {

const std::string kArmDir = std::string(EBBA_TEST_DATA_DIR) + "/robots/arm";

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A copy of the arm test robot with text replacements in its files.
class BadRobot : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ebba_badrobot_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    yaml_ = slurp(kArmDir + "/robot.yaml");
    urdf_ = slurp(kArmDir + "/robot.urdf");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write() {
    std::ofstream(dir_ / "robot.yaml") << yaml_;
    std::ofstream(dir_ / "robot.urdf") << urdf_;
  }
  // Loads and returns the error message ("" if it loaded).
  std::string load() {
    write();
    try {
      loadRobotDescription(dir_.string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  void replace(std::string& s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    s.replace(p, from.size(), to);
  }
  fs::path dir_;
  std::string yaml_, urdf_;
};

}  // namespace

TEST_F(BadRobot, TheUnmodifiedCopyLoads) {
  EXPECT_EQ(load(), "");
}

TEST_F(BadRobot, MalformedUrdf) {
  replace(urdf_, "</robot>", "");
  const std::string e = load();
  EXPECT_NE(e.find("robot.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid URDF"), std::string::npos) << e;
}

TEST_F(BadRobot, MissingUrdfFile) {
  replace(yaml_, "urdf: robot.urdf", "urdf: nowhere.urdf");
  const std::string e = load();
  EXPECT_NE(e.find("nowhere.urdf"), std::string::npos) << e;
  EXPECT_NE(e.find("cannot open"), std::string::npos) << e;
}

TEST_F(BadRobot, MalformedYamlNamesTheLine) {
  replace(yaml_, "stand_height: 0.05", "stand_height: [0.05");
  const std::string e = load();
  EXPECT_NE(e.find("robot.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax"), std::string::npos) << e;
}

TEST_F(BadRobot, UnknownFieldNamesFieldAndLine) {
  replace(yaml_, "stand_height: 0.05", "stand_height: 0.05\nstand_heigth: 0.05");
  const std::string e = load();
  EXPECT_NE(e.find("robot.yaml:12"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field 'stand_heigth'"), std::string::npos) << e;
}

TEST_F(BadRobot, MissingField) {
  replace(yaml_, "stand_height: 0.05\n", "");
  const std::string e = load();
  EXPECT_NE(e.find("missing field 'stand_height'"), std::string::npos) << e;
}

TEST_F(BadRobot, WrongTypeField) {
  replace(yaml_, "position_gain: 40.0", "position_gain: fast");
  const std::string e = load();
  EXPECT_NE(e.find("servo.position_gain"), std::string::npos) << e;
  EXPECT_NE(e.find("not a number"), std::string::npos) << e;
}

TEST_F(BadRobot, PerStepContactParametersAreRejectedWithTheirReplacement) {
  replace(yaml_, "position_gain: 40.0", "position_gain: 40.0\ncontact:\n  foot: {soft_erp: 0.2}");
  const std::string e = load();
  EXPECT_NE(e.find("contact.foot.soft_erp"), std::string::npos) << e;
  EXPECT_NE(e.find("stiffness"), std::string::npos) << e;
}

TEST_F(BadRobot, ContactStiffnessMustBePositive) {
  replace(yaml_, "position_gain: 40.0",
          "position_gain: 40.0\ncontact:\n  body: {stiffness: 0, damping: 10}");
  const std::string e = load();
  EXPECT_NE(e.find("contact.body.stiffness"), std::string::npos) << e;
  replace(yaml_, "stiffness: 0, damping: 10", "stiffness: 1e6, damping: -1");
  const std::string e2 = load();
  EXPECT_NE(e2.find("contact.body.damping"), std::string::npos) << e2;
}

TEST_F(BadRobot, ContactSoftnessIsRead) {
  replace(yaml_, "position_gain: 40.0",
          "position_gain: 40.0\ncontact:\n  foot: {mu: 0.7, stiffness: 3.0e6, damping: 2.0e3}");
  write();
  const RobotDescription d = loadRobotDescription(dir_.string());
  EXPECT_DOUBLE_EQ(d.foot_contact.mu, 0.7);
  EXPECT_DOUBLE_EQ(d.foot_contact.stiffness, 3.0e6);
  EXPECT_DOUBLE_EQ(d.foot_contact.damping, 2.0e3);
  EXPECT_DOUBLE_EQ(d.body_contact.stiffness, ContactSpec{}.stiffness);
}

TEST_F(BadRobot, LegNamesUnknownJoint) {
  replace(yaml_, "joints: [shoulder]", "joints: [elbow]");
  const std::string e = load();
  EXPECT_NE(e.find("no joint 'elbow'"), std::string::npos) << e;
}

TEST_F(BadRobot, StandPoseOutsideLimits) {
  replace(yaml_, "shoulder: 0.0", "shoulder: 3.0");
  const std::string e = load();
  EXPECT_NE(e.find("outside the joint limits"), std::string::npos) << e;
}

TEST_F(BadRobot, MovingLinkWithoutMass) {
  replace(urdf_, "<mass value=\"0.5\"/>", "<mass value=\"0.0\"/>");
  const std::string e = load();
  EXPECT_NE(e.find("has no mass"), std::string::npos) << e;
}

TEST_F(BadRobot, UnphysicalInertia) {
  replace(urdf_, "ixx=\"0.0001\" ixy=\"0\" ixz=\"0\" iyy=\"0.00385\"",
          "ixx=\"0.0001\" ixy=\"0\" ixz=\"0\" iyy=\"0.5\"");
  const std::string e = load();
  EXPECT_NE(e.find("inertia tensor is not physical"), std::string::npos) << e;
}

TEST_F(BadRobot, MeshCollisionIsRejected) {
  replace(urdf_, "<sphere radius=\"0.02\"/>", "<mesh filename=\"foot.stl\"/>");
  const std::string e = load();
  EXPECT_NE(e.find("mesh collision shapes are not supported"), std::string::npos) << e;
}

TEST_F(BadRobot, JointWithoutLimits) {
  replace(urdf_, "<limit lower=\"-2.0\" upper=\"2.0\" effort=\"30\" velocity=\"3.0\"/>", "");
  const std::string e = load();
  EXPECT_NE(e.find("shoulder"), std::string::npos) << e;
}

TEST(RobotLookup, UnknownRobotNameListsTheShippedOnes) {
  try {
    resolveRobotDir("octopod");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown robot 'octopod'"), std::string::npos) << m;
    EXPECT_NE(m.find("hexapod"), std::string::npos) << m;
  }
}

TEST(RobotLookup, MissingFolderAndMissingYaml) {
  EXPECT_THROW(resolveRobotDir("/nonexistent/robot"), InputError);
  const fs::path empty = fs::temp_directory_path() / "ebba_empty_robot_dir";
  fs::create_directories(empty);
  try {
    resolveRobotDir(empty.string());
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no robot.yaml"), std::string::npos);
  }
  fs::remove_all(empty);
}
