// Bad robot input: every case gives an InputError naming the file and the reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "core/input_error.h"
#include "core/resources.h"
#include "core/robot_description.h"
#include "sim/world.h"

#include "robot_copy_fixture.h"

using namespace ebba;
namespace fs = std::filesystem;

namespace {

// The arm test robot's copy with text replacements in its files.
class BadRobot : public RobotCopyTest {
 protected:
  void replace(std::string& s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    ASSERT_NE(p, std::string::npos) << from;
    s.replace(p, from.size(), to);
  }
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
  ASSERT_EQ(load(), "");
  const RobotDescription& d = desc_;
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

// A massless link is merged with the links fixed to it (as in Gazebo and PyBullet); only a
// moving rigid body without any mass is an error.
TEST_F(BadRobot, MovingLinkWithoutMass) {
  replace(urdf_, "<mass value=\"0.5\"/>", "<mass value=\"0.0\"/>");
  EXPECT_EQ(load(), "");  // the arm's foot, fixed to it, carries 0.1 kg
  replace(urdf_, "<mass value=\"0.1\"/>", "<mass value=\"0.0\"/>");
  const std::string e = load();
  EXPECT_NE(e.find("robot.urdf:"), std::string::npos) << e;
  EXPECT_NE(e.find("link 'arm' is moved by joint 'shoulder' but has no mass"), std::string::npos)
      << e;
}

TEST_F(BadRobot, UnphysicalInertia) {
  replace(urdf_, "ixx=\"0.0001\" ixy=\"0\" ixz=\"0\" iyy=\"0.00385\"",
          "ixx=\"0.0001\" ixy=\"0\" ixz=\"0\" iyy=\"0.5\"");
  const std::string e = load();
  EXPECT_NE(e.find("inertia tensor is not physical"), std::string::npos) << e;
}

TEST_F(BadRobot, AMissingCollisionMeshNamesTheFile) {
  replace(urdf_, "<sphere radius=\"0.02\"/>", "<mesh filename=\"foot.stl\"/>");
  const std::string e = load();
  EXPECT_NE(e.find("robot.urdf:"), std::string::npos) << e;
  EXPECT_NE(e.find("collision mesh"), std::string::npos) << e;
  EXPECT_NE(e.find("foot.stl"), std::string::npos) << e;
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

// ---- power model and scoring limits (robot.yaml `power`, `scoring`) ----

namespace {
const char* kArmPower =
    "power:\n"
    "  electronics_w: 10.0\n"
    "  drives:\n"
    "    shoulder_drive:\n"
    "      joints: [shoulder]\n"
    "      electronics_w: 2.0\n"
    "      torque_constant_nm_per_a: 0.05\n"
    "      resistance_ohm: 2.0\n"
    "      gear_ratio: 100\n"
    "      gear_efficiency: 0.5\n"
    "      no_load_torque_nm: 0.01\n"
    "scoring:\n"
    "  efficiency_wh_per_m: [0.7, 1.4]\n";
}  // namespace

TEST_F(BadRobot, PowerAndScoringSectionsLoad) {
  yaml_ += kArmPower;
  ASSERT_EQ(load(), "");
  const RobotDescription& r = desc_;
  EXPECT_DOUBLE_EQ(r.power.electronics_w, 10.0);
  ASSERT_EQ(r.power.drives.size(), 1u);
  EXPECT_EQ(r.power.drives[0].name, "shoulder_drive");
  EXPECT_DOUBLE_EQ(r.power.drives[0].outputTorquePerAmp(), 2.5);
  ASSERT_EQ(r.power.drive_of_joint, std::vector<int>{0});
  ASSERT_TRUE(r.scoring.efficiency_wh_per_m.has_value());
  EXPECT_DOUBLE_EQ((*r.scoring.efficiency_wh_per_m)[1], 1.4);
  EXPECT_FALSE(r.scoring.power_w.has_value());
}

TEST_F(BadRobot, PowerErrorsNameTheField) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases = {
      {"      joints: [shoulder]\n", "      joints: [elbow]\n", "no driven joint 'elbow'"},
      {"      joints: [shoulder]\n", "      joints: [foot_fixed]\n",
       "no driven joint 'foot_fixed'"},
      {"      gear_efficiency: 0.5\n", "      gear_efficiency: 1.5\n",
       "'power.drives.shoulder_drive.gear_efficiency'"},
      {"      gear_ratio: 100\n", "      gear_ratio: 0\n", "must be > 0"},
      {"      resistance_ohm: 2.0\n", "      resistance_ohm: -1\n", "must be >= 0"},
      {"      torque_constant_nm_per_a: 0.05\n", "", "torque_constant_nm_per_a"},
      {"      joints: [shoulder]\n", "      joints: []\n", "expected a list of driven joint names"},
      {"  electronics_w: 10.0\n", "  electronics_w: 10.0\n  copper_loss_w_per_nm2: 0.03\n",
       "replaced by 'power.drives'"},
      {"  efficiency_wh_per_m: [0.7, 1.4]\n", "  efficiency_wh_per_m: [0.7, 0.7]\n",
       "the two limits must differ"},
      {"  efficiency_wh_per_m: [0.7, 1.4]\n", "  efficiency_wh_per_m: [0.7]\n",
       "scoring.efficiency_wh_per_m"},
      {"  efficiency_wh_per_m: [0.7, 1.4]\n",
       "  efficiency_wh_per_m: [0.7, 1.4]\n  power: [1, 2]\n", "unknown field 'scoring.power'"},
  };
  const std::string base = yaml_;
  for (const auto& c : cases) {
    yaml_ = base + kArmPower;
    replace(yaml_, c.from, c.to);
    const std::string e = load();
    EXPECT_NE(e.find("robot.yaml:"), std::string::npos) << c.to << " -> " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.to << " -> " << e;
  }
}

TEST_F(BadRobot, AJointInTwoDrivesIsAnError) {
  yaml_ += kArmPower;
  replace(yaml_, "      joints: [shoulder]\n", "      joints: [shoulder, shoulder]\n");
  const std::string e = load();
  EXPECT_NE(e.find("already has the drive 'shoulder_drive'"), std::string::npos) << e;
}

// Every driven joint needs a drive class: a joint left out would silently cost nothing.
TEST(RobotPower, AJointWithoutADriveIsAnError) {
  const fs::path src = resolveRobotDir("hexapod");
  const fs::path dir = fs::temp_directory_path() / "ebba_hexapod_nodrive";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(src / "robot.urdf", dir / "robot.urdf");
  std::string yaml = slurp((src / "robot.yaml").string());
  const std::string from = "joints: [fl_coxa, fr_coxa, ";  // the coxa drive class
  const auto at = yaml.find(from);
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, from.size(), "joints: [");
  std::ofstream(dir / "robot.yaml") << yaml;
  try {
    loadRobotDescription(dir.string());
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("driven joint 'fl_coxa' has no drive class"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("power.drives"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// robot.yaml's `physics:` section: the solver settings measured for the robot. Given fields
// replace the defaults (sim::robotPhysics), the others keep them; every bad value names the
// field and its line, and the warm start with a stiffer loop than it allows names robot.yaml.
TEST_F(BadRobot, PhysicsSectionSetsTheRobotsPhysics) {
  const std::string base = yaml_;
  yaml_ = base + "physics:\n  servo_damping: 20\n  warm_start: true\n  iterations: 12\n";
  ASSERT_EQ(load(), "");
  const sim::PhysicsParams p = sim::robotPhysics(desc_);
  EXPECT_DOUBLE_EQ(p.servo_damping, 20.0);
  EXPECT_TRUE(p.warm_start);
  EXPECT_EQ(p.iterations, 12);
  const sim::PhysicsParams defaults;
  EXPECT_DOUBLE_EQ(p.step_s, defaults.step_s);
  EXPECT_EQ(p.sweep_order, defaults.sweep_order);
  EXPECT_EQ(p.stepper, defaults.stepper);
  // Without the section, the defaults.
  yaml_ = base;
  ASSERT_EQ(load(), "");
  EXPECT_EQ(sim::robotPhysics(desc_).iterations, defaults.iterations);
  EXPECT_FALSE(sim::robotPhysics(desc_).warm_start);
  // The shipped robots: the hexapod at its measured fast setting, the quadruped at the defaults.
  const sim::PhysicsParams hex =
      sim::robotPhysics(loadRobotDescription(resolveRobotDir("hexapod")));
  EXPECT_TRUE(hex.warm_start);
  EXPECT_EQ(hex.iterations, 10);
  EXPECT_EQ(hex.sweep_order, sim::SweepOrder::Trunk);
  EXPECT_LE(hex.servo_damping, sim::kWarmStartMaxServoDamping);
  EXPECT_FALSE(sim::robotPhysics(loadRobotDescription(resolveRobotDir("quadruped"))).warm_start);
}

// robot.yaml's `follower: hold_cycles`: the trajectory follower's hold while nothing is kept.
// 0.5 step cycles unless the robot declares another (the quadruped: 2); bad values name the field.
TEST_F(BadRobot, FollowerHoldIsTheRobotsAndChecked) {
  const std::string base = yaml_;
  ASSERT_EQ(load(), "");
  EXPECT_DOUBLE_EQ(desc_.follow_hold_cycles, 0.5);
  yaml_ = base + "follower:\n  hold_cycles: 1.5\n";
  ASSERT_EQ(load(), "");
  EXPECT_DOUBLE_EQ(desc_.follow_hold_cycles, 1.5);
  EXPECT_DOUBLE_EQ(loadRobotDescription(resolveRobotDir("quadruped")).follow_hold_cycles, 2.0);
  EXPECT_DOUBLE_EQ(loadRobotDescription(resolveRobotDir("hexapod")).follow_hold_cycles, 0.5);
  for (const auto& [section, expect] : std::vector<std::pair<std::string, std::string>>{
           {"  hold_cycles: 11\n", "field 'follower.hold_cycles': must be 0 .. 10 step cycles"},
           {"  hold_cycles: -1\n", "must be 0 .. 10"},
           {"  hold_cycles: long\n", "follower.hold_cycles"},
           {"  hold: 2\n", "unknown field 'follower.hold'"}}) {
    yaml_ = base + "follower:\n" + section;
    const std::string e = load();
    EXPECT_NE(e.find("robot.yaml:"), std::string::npos) << section << " -> " << e;
    EXPECT_NE(e.find(expect), std::string::npos) << section << " -> " << e;
  }
}

// robot.yaml's `follower: max_velocity_x`: the follower's top forward speed, 0.1 m/s unless the
// robot declares another (the hexapod: 0.15, the thesis' 5.3.1); bad values name the field.
TEST_F(BadRobot, FollowerTopSpeedIsTheRobotsAndChecked) {
  const std::string base = yaml_;
  ASSERT_EQ(load(), "");
  EXPECT_DOUBLE_EQ(desc_.follow_max_velocity_x, 0.1);
  yaml_ = base + "follower:\n  max_velocity_x: 0.2\n";
  ASSERT_EQ(load(), "");
  EXPECT_DOUBLE_EQ(desc_.follow_max_velocity_x, 0.2);
  EXPECT_DOUBLE_EQ(desc_.follow_hold_cycles, 0.5);  // the other key keeps its default
  EXPECT_DOUBLE_EQ(loadRobotDescription(resolveRobotDir("hexapod")).follow_max_velocity_x, 0.15);
  EXPECT_DOUBLE_EQ(loadRobotDescription(resolveRobotDir("quadruped")).follow_max_velocity_x, 0.1);
  for (const auto& [section, expect] : std::vector<std::pair<std::string, std::string>>{
           {"  max_velocity_x: 0\n", "field 'follower.max_velocity_x': must be 0.01 .. 1 m/s"},
           {"  max_velocity_x: 1.5\n", "must be 0.01 .. 1 m/s"},
           {"  max_velocity_x: fast\n", "follower.max_velocity_x"},
           {"  max_velocity: 0.1\n", "unknown field 'follower.max_velocity'"}}) {
    yaml_ = base + "follower:\n" + section;
    const std::string e = load();
    EXPECT_NE(e.find("robot.yaml:"), std::string::npos) << section << " -> " << e;
    EXPECT_NE(e.find(expect), std::string::npos) << section << " -> " << e;
  }
}

TEST_F(BadRobot, PhysicsErrorsNameTheField) {
  struct Case {
    std::string section, expect;
  };
  const std::vector<Case> cases = {
      {"  iterations: 0\n", "robot.yaml:15: field 'physics.iterations': must be 1 .. 1000"},
      {"  iterations: many\n", "physics.iterations"},
      {"  step_s: 0.1\n", "'physics.step_s': must be in (0, 0.01] s"},
      {"  stepper: direct\n", "must be quickstep or exact, got 'direct'"},
      {"  servo_damping: -1\n", "'physics.servo_damping': must be > 0"},
      {"  sor: 2\n", "'physics.sor': must be in (0, 2)"},
      {"  warm_start: sometimes\n", "expected true or false, got 'sometimes'"},
      {"  sweep_order: leaves\n", "must be creation or trunk, got 'leaves'"},
      {"  iteratons: 10\n", "unknown field 'physics.iteratons'"},
      // The warm start with the defaults' rigid loop, or a stiffer one than it allows.
      {"  warm_start: true\n",
       "robot.yaml:15: field 'physics.warm_start': needs the compliant velocity loop: "
       "servo_damping 30 or less in this section"},
      {"  servo_damping: 31\n  warm_start: on\n", "'physics.warm_start': needs the compliant"},
  };
  const std::string base = yaml_;
  for (const auto& c : cases) {
    yaml_ = base + "physics:\n" + c.section;
    const std::string e = load();
    EXPECT_NE(e.find("robot.yaml:"), std::string::npos) << c.section << " -> " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.section << " -> " << e;
  }
}
