// LibraryConfig: the shipped hexapod and quadruped configurations (Table 5.1, Table 7.1), behavior
// narrowing and defaults, the self-contained YAML round trip, and errors with file and line.
#include <gtest/gtest.h>

#include <string>

#include "adaptation/library_config.h"
#include "core/input_error.h"

namespace ebba::adaptation {
namespace {

using control::Param;
using control::paramIndex;

const char* kMinimal = R"(robot: hexapod
id_prefix: S
setups:
  sim: {code: S}
motion_controllers:
  cpg: {}
actions:
  walk:
    motion_controllers: [cpg]
    commanded: [velocity_x]
    maximize: [ssm]
    minimize: [power]
context_limits:
  slope_x: [-35, 35]
  slope_y: [-35, 35]
  obstacle_height: [-0.1, 0.4]
  roughness: [0, 100]
performance_limits:
  velocity_x: [-0.1, 0.4]
  velocity_y: [-0.1, 0.1]
  velocity_rot: [-10, 10]
  body_height: [0.15, 0.5]
  body_width: [0.5, 1.3]
  ssm: [0.0, 0.5]
  dsa: [0, 65]
  power: [50, 450]
  epd: [0, 4]
  vibration: [0, 10]
)";

// The line and message of the InputError that parsing `text` throws.
std::string errorOf(const std::string& text, int* line = nullptr) {
  try {
    LibraryConfig::loadString(text, "bad.yaml");
  } catch (const InputError& e) {
    if (line) *line = e.line();
    return e.what();
  }
  return "no error";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

TEST(LibraryConfig, ShippedHexapodHasTable51Limits) {
  const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  EXPECT_EQ(c.robot, "hexapod");
  EXPECT_EQ(c.id_prefix, 'S');
  const double z[4][2] = {{-35, 35}, {-35, 35}, {-0.1, 0.4}, {0, 100}};
  for (int i = 0; i < kContextSize; ++i) {
    EXPECT_EQ(c.context_limits[i].min, z[i][0]) << contextInfo()[i].name;
    EXPECT_EQ(c.context_limits[i].max, z[i][1]) << contextInfo()[i].name;
  }
  const double p[10][2] = {{-0.1, 0.4}, {-0.1, 0.1}, {-10, 10}, {0.15, 0.5}, {0.5, 1.3},
                           {0.0, 0.5},  {0, 65},     {50, 450}, {0, 4},      {0, 10}};
  for (int i = 0; i < kPerformanceSize; ++i) {
    EXPECT_EQ(c.performance_limits[i].min, p[i][0]) << performanceInfo()[i].name;
    EXPECT_EQ(c.performance_limits[i].max, p[i][1]) << performanceInfo()[i].name;
  }
  EXPECT_EQ(c.adaptableCount(), control::kBehaviorSize);
  ASSERT_NE(c.findSetup("sim"), nullptr);
  EXPECT_EQ(c.findSetup("real")->code, 'R');
  const ActionConfig* walk = c.findAction("walk");
  ASSERT_NE(walk, nullptr);
  using PF = PerformanceFeature;
  EXPECT_EQ(walk->targets[int(PF::velocity_x)], TargetKind::Commanded);
  EXPECT_EQ(walk->targets[int(PF::body_width)], TargetKind::Commanded);
  EXPECT_EQ(walk->targets[int(PF::ssm)], TargetKind::Maximize);
  EXPECT_EQ(walk->targets[int(PF::dsa)], TargetKind::Maximize);
  EXPECT_EQ(walk->targets[int(PF::power)], TargetKind::Minimize);
  EXPECT_EQ(walk->targets[int(PF::vibration)], TargetKind::Minimize);
  // Defaults are the robot's (resources/robots/hexapod/robot.yaml).
  EXPECT_EQ(c.behavior.limits(Param::t_cycle).def, 2.0);
  EXPECT_EQ(c.behavior.limits(Param::body_shift_z).min, 0.12);
}

// Table 7.1's eight, and the stance width and body pitch of the DRC presets.
TEST(LibraryConfig, ShippedQuadrupedAdaptsTable71ParametersAndTheObstaclePosture) {
  const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  EXPECT_EQ(c.id_prefix, 'C');
  EXPECT_EQ(c.adaptableCount(), 10);
  for (const char* name :
       {"step_length_z", "turn_rate", "t_cycle", "phase_shift", "step_base_x", "body_shift_x",
        "body_shift_z", "com_cpg_scale", "step_base_y", "body_rot_pitch"}) {
    EXPECT_TRUE(c.adaptable[paramIndex(name)]) << name;
  }
  EXPECT_FALSE(c.adaptable[paramIndex("step_length_x")]);
  const auto& power = c.performance_limits[int(PerformanceFeature::power)];
  EXPECT_EQ(power.min, 40.0);
  EXPECT_EQ(power.max, 400.0);
  EXPECT_EQ(c.performance_limits[int(PerformanceFeature::velocity_x)].max, 0.2);
  EXPECT_EQ(c.behavior.limits(Param::t_cycle).def, 4.0);  // Table 7.1 default
}

TEST(LibraryConfig, MetaTargetsAreTheirBestLimits) {
  const LibraryConfig c = LibraryConfig::loadString(kMinimal, "min.yaml");
  Performance cmd{};
  cmd.fill(0.123);
  const Performance t = c.targetValues("walk", cmd);
  EXPECT_EQ(t[int(PerformanceFeature::velocity_x)], 0.123);
  EXPECT_EQ(t[int(PerformanceFeature::ssm)], 0.5);           // maximize: upper limit
  EXPECT_EQ(t[int(PerformanceFeature::power)], 50.0);        // minimize: lower limit
  EXPECT_TRUE(std::isnan(t[int(PerformanceFeature::dsa)]));  // not part of this action
  EXPECT_THROW(c.targetValues("run", cmd), InputError);
}

TEST(LibraryConfig, NarrowsBehaviorLimitsAndOverridesDefaults) {
  const std::string text = std::string(kMinimal) +
                           "behavior:\n"
                           "  adaptable: [t_cycle, step_length_x]\n"
                           "  limits:\n"
                           "    t_cycle: [1.5, 4.0]\n"
                           "    step_length_x: [0.0, 0.2, 0.1]\n"
                           "  defaults:\n"
                           "    t_cycle: 3.0\n";
  const LibraryConfig c = LibraryConfig::loadString(text, "narrow.yaml");
  EXPECT_EQ(c.behavior.limits(Param::t_cycle).min, 1.5);
  EXPECT_EQ(c.behavior.limits(Param::t_cycle).max, 4.0);
  EXPECT_EQ(c.behavior.limits(Param::t_cycle).def, 3.0);
  EXPECT_EQ(c.behavior.limits(Param::step_length_x).def, 0.1);
  EXPECT_EQ(c.behavior.limits(Param::t_lift).def, 0.1);  // robot's, untouched
  EXPECT_EQ(c.adaptableCount(), 2);
}

TEST(LibraryConfig, SelfContainedYamlRoundTrips) {
  const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  const std::string yaml = c.toYaml();
  const LibraryConfig d = LibraryConfig::fromYaml(YamlNode::loadString(yaml, "stored"), nullptr);
  EXPECT_EQ(d.toYaml(), yaml);
  EXPECT_EQ(d.adaptable, c.adaptable);
  for (int i = 0; i < control::kBehaviorSize; ++i) {
    EXPECT_EQ(d.behavior.limits(i).min, c.behavior.limits(i).min);
    EXPECT_EQ(d.behavior.limits(i).max, c.behavior.limits(i).max);
    EXPECT_EQ(d.behavior.limits(i).def, c.behavior.limits(i).def);
  }
  EXPECT_EQ(d.description, c.description);
}

TEST(LibraryConfig, UnknownFieldIsAnErrorWithLine) {
  int line = 0;
  const std::string msg =
      errorOf(replaced(kMinimal, "id_prefix: S\n", "id_prefix: S\nsetpus: {}\n"), &line);
  EXPECT_NE(msg.find("bad.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("setpus"), std::string::npos) << msg;
  EXPECT_EQ(line, 3);
}

TEST(LibraryConfig, MinAboveMaxIsAnErrorWithLine) {
  int line = 0;
  const std::string msg =
      errorOf(replaced(kMinimal, "slope_y: [-35, 35]", "slope_y: [35, -35]"), &line);
  EXPECT_EQ(line, 15) << msg;
  EXPECT_NE(msg.find("min must be less than max"), std::string::npos) << msg;
}

TEST(LibraryConfig, UnknownParameterIsAnErrorWithLine) {
  int line = 0;
  const std::string msg = errorOf(std::string(kMinimal) +
                                      "behavior:\n"
                                      "  adaptable: [t_cycle, t_cylce]\n",
                                  &line);
  EXPECT_EQ(line, 30) << msg;
  EXPECT_NE(msg.find("unknown behavior parameter 't_cylce'"), std::string::npos) << msg;
  const std::string msg2 = errorOf(std::string(kMinimal) +
                                       "behavior:\n"
                                       "  limits: {t_cylce: [1, 2]}\n",
                                   &line);
  EXPECT_EQ(line, 30) << msg2;
  EXPECT_NE(msg2.find("t_cylce"), std::string::npos) << msg2;
}

TEST(LibraryConfig, NarrowingBeyondTheRobotIsAnError) {
  int line = 0;
  const std::string msg = errorOf(std::string(kMinimal) +
                                      "behavior:\n"
                                      "  limits:\n"
                                      "    t_cycle: [0.5, 4.0]\n",
                                  &line);
  EXPECT_EQ(line, 31) << msg;
  EXPECT_NE(msg.find("exceed the robot's"), std::string::npos) << msg;
  const std::string msg2 = errorOf(std::string(kMinimal) +
                                       "behavior:\n"
                                       "  defaults: {t_cycle: 9}\n",
                                   &line);
  EXPECT_EQ(line, 30) << msg2;
  EXPECT_NE(msg2.find("outside the limits"), std::string::npos) << msg2;
}

TEST(LibraryConfig, BadTargetsAndControllersAreErrors) {
  int line = 0;
  std::string msg =
      errorOf(replaced(kMinimal, "commanded: [velocity_x]", "commanded: [speed]"), &line);
  EXPECT_EQ(line, 10) << msg;
  EXPECT_NE(msg.find("unknown performance feature 'speed'"), std::string::npos) << msg;
  msg = errorOf(replaced(kMinimal, "maximize: [ssm]", "maximize: [velocity_x]"), &line);
  EXPECT_NE(msg.find("listed twice"), std::string::npos) << msg;
  msg =
      errorOf(replaced(kMinimal, "motion_controllers: [cpg]", "motion_controllers: [zmp]"), &line);
  EXPECT_EQ(line, 9) << msg;
  EXPECT_NE(msg.find("unknown motion controller 'zmp'"), std::string::npos) << msg;
  msg = errorOf(replaced(kMinimal, "  roughness: [0, 100]\n", ""), &line);
  EXPECT_NE(msg.find("roughness"), std::string::npos) << msg;
}

}  // namespace
}  // namespace ebba::adaptation
