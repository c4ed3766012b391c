// `ebba robot init/check` and the shared --package-path option as a user runs them; bad URDFs
// give exit status 2 and a message naming the file and line, never a crash.
#include <gtest/gtest.h>

#include "cli_run.h"
#include "core/resources.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using Result = CliResult;

Result run(const std::string& args) {
  return runCli(args);
}

const std::string kPublic = std::string(EBBA_TEST_DATA_DIR) + "/robots/public/";

fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("ebba_cli_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

}  // namespace

TEST(CliRobot, InitThenCheckThenSim) {
  const fs::path out = tempDir("go1");
  Result r =
      run("robot init --urdf " + kPublic + "go1_description/urdf/go1.urdf --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("4 legs (fl -> FL_foot, fr -> FR_foot, rl -> RL_foot, rr -> RR_foot)"),
            std::string::npos)
      << r.out;
  // A second init does not overwrite without --force.
  r = run("robot init --urdf " + kPublic + "go1_description/urdf/go1.urdf --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
  r = run("robot check --robot " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("all checks passed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("static stability margin"), std::string::npos) << r.out;
  r = run("sim --robot " + out.string() + " --track flat --duration 0.5");
  EXPECT_EQ(r.status, 0) << r.out;
  fs::remove_all(out);
}

// robot init also writes the robot's library configuration: a library can be created for the
// robot folder, knowledge generated into it, and its identifiers carry the robot's letter.
TEST(CliRobot, InitWritesTheLibraryConfigurationSoTheRobotCanLearn) {
  const fs::path out = tempDir("go1lib");
  Result r =
      run("robot init --urdf " + kPublic + "go1_description/urdf/go1.urdf --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  ASSERT_TRUE(fs::exists(out / "library.yaml")) << r.out;
  EXPECT_NE(r.out.find("library.yaml"), std::string::npos) << r.out;
  const std::string lib = (out / "go1.ebba").string();
  r = run("kb create --robot " + out.string() + " --library " + lib);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("robot " + out.filename().string()), std::string::npos) << r.out;
  std::ofstream(out / "grid.yaml") << "description: two cycle times\n"
                                      "parameters:\n  t_cycle: {range: [4.0, 4.5], values: 2}\n"
                                      "noise: 0\nbase: default\nvelocity: [0.05, 0, 0]\n"
                                      "evaluation_s: 20\nwarmup_cycles: 1\n";
  r = run("kb generate --robot " + out.string() + " --grid " + (out / "grid.yaml").string() +
          " --scenarios " + ebba::resourceRoot() + "/generation/flat.yaml --library " + lib);
  ASSERT_EQ(r.status, 0) << r.out;
  r = run("kb stats --library " + lib);
  ASSERT_EQ(r.status, 0) << r.out;
  // The first letter of the robot's name (the folder's: ebba_cli_go1lib_PID -> E).
  EXPECT_NE(r.out.find("ESA_Auto"), std::string::npos) << r.out;
  fs::remove_all(out);
}

TEST(CliRobot, StandHeightOptionAndUnreachableHeight) {
  const fs::path out = tempDir("a1");
  Result r = run("robot init --urdf " + kPublic + "a1_description/urdf/a1.urdf --out " +
                 out.string() + " --stand-height 0.25");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("stand height 0.25 m"), std::string::npos) << r.out;
  r = run("robot init --urdf " + kPublic + "a1_description/urdf/a1.urdf --out " + out.string() +
          " --force --stand-height 2.0");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no stand pose"), std::string::npos) << r.out;
  fs::remove_all(out);
}

// A check that fails: the behavior limits of a robot.yaml edited beyond the legs' reach.
TEST(CliRobot, CheckReportsUnreachableLimits) {
  const fs::path out = tempDir("anymal");
  ASSERT_EQ(run("robot init --urdf " + kPublic + "anymal_b_simple_description/urdf/anymal.urdf " +
                "--out " + out.string())
                .status,
            0);
  std::ifstream in(out / "robot.yaml");
  std::string y((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = y.find("  step_length_x: [");
  ASSERT_NE(at, std::string::npos);
  y.replace(at, y.find('\n', at) - at, "  step_length_x: [-2.0, 2.0, 0.0]");
  std::ofstream(out / "robot.yaml") << y;
  const Result r = run("robot check --robot " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("FAIL step_length_x limits"), std::string::npos) << r.out;
  fs::remove_all(out);
}

// The robot init of a URDF with mesh visuals whose package is elsewhere: --package-path.
TEST(CliRobot, PackagePathOption) {
  const fs::path ws = tempDir("ws");
  const fs::path urdfDir = ws / "elsewhere";
  fs::create_directories(urdfDir);
  fs::copy_file(kPublic + "go1_description/urdf/go1.urdf", urdfDir / "go1.urdf");
  const fs::path out = ws / "robot";
  Result r = run("robot init --urdf " + (urdfDir / "go1.urdf").string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("no package 'go1_description'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("go1.urdf:"), std::string::npos) << r.out;
  r = run("robot init --package-path " + kPublic + " --urdf " + (urdfDir / "go1.urdf").string() +
          " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  // Every command takes it: sim loads the robot with its meshes resolved the same way.
  r = run("sim --robot " + out.string() + " --track flat --duration 0.2 --package-path=" + kPublic);
  EXPECT_EQ(r.status, 0) << r.out;
  r = run("sim --robot " + out.string() + " --track flat --duration 0.2 --package-path");
  EXPECT_EQ(r.status, 2) << r.out;
  fs::remove_all(ws);
}

// 200,000 nested elements: exit status 2 with the file and line, not SIGSEGV.
TEST(CliRobot, DeeplyNestedUrdfIsABadInputNotACrash) {
  const fs::path dir = tempDir("deep");
  fs::create_directories(dir);
  std::string u = "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n";
  for (int i = 0; i < 200000; ++i) u += "<link>";
  u += "\n</robot>\n";
  std::ofstream(dir / "robot.urdf") << u;
  std::ofstream(dir / "robot.yaml") << "name: deep\nurdf: robot.urdf\nbase_link: a\nlegs: []\n"
                                       "stand_pose: {}\nstand_height: 0.1\n";
  Result r = run("sim --robot " + dir.string() + " --track flat --duration 0.1");
  EXPECT_EQ(r.status, 2) << r.out.substr(0, 400);
  EXPECT_NE(r.out.find("robot.urdf:3: XML elements nested deeper than 64"), std::string::npos)
      << r.out.substr(0, 400);
  r = run("robot init --urdf " + (dir / "robot.urdf").string() + " --out " +
          (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.out.substr(0, 400);
  fs::remove_all(dir);
}

TEST(CliRobot, XacroInputSaysToRunXacro) {
  const fs::path dir = tempDir("xacro");
  fs::create_directories(dir);
  std::ofstream(dir / "robot.urdf.xacro")
      << "<?xml version=\"1.0\"?>\n<robot name=\"r\" "
         "xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n"
         "  <xacro:property name=\"l\" value=\"0.2\"/>\n</robot>\n";
  const Result r = run("robot init --urdf " + (dir / "robot.urdf.xacro").string() + " --out " +
                       (dir / "out").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("robot.urdf.xacro:3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("run `xacro"), std::string::npos) << r.out;
  fs::remove_all(dir);
}
