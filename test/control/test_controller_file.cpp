// Controller files (README: Controller files): the walking controller's options as a YAML map,
// applied onto the options a command starts from; bad input names the file, line and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "control/controller_file.h"
#include "core/input_error.h"

namespace ebba::control {
namespace {

namespace fs = std::filesystem;
const std::string kResources = EBBA_RESOURCE_DIR;

// The message of the InputError `f` throws, or "" when it throws none.
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerFile, KeysGivenReplaceTheOptionsAndTheOthersStay) {
  ControllerOptions o;
  o.lift_guard_margin = 0.05;  // what the command started from, not the thesis'
  applyControllerYaml(
      YamlNode::loadString("edr_inhibition: corner\nattitude_gain: 0.5\n", "c.yaml"), o);
  EXPECT_EQ(o.edr_inhibition, EdrInhibitionRule::Corner);
  EXPECT_EQ(o.attitude_gain, 0.5);
  EXPECT_EQ(o.lift_guard_margin, 0.05);
  const ControllerOptions thesis;
  EXPECT_EQ(o.lift_guard_s, thesis.lift_guard_s);
  EXPECT_EQ(o.gravity_com_rate, thesis.gravity_com_rate);
  // Every key, at the ends of the ranges the command lines accept.
  applyControllerYaml(YamlNode::loadString("edr_inhibition: axes\nlift_guard_s: 10\n"
                                           "lift_guard_margin: -0.1\nattitude_gain: 0\n"
                                           "gravity_com_rate: 20\n",
                                           "c.yaml"),
                      o);
  EXPECT_EQ(o.edr_inhibition, EdrInhibitionRule::Axes);
  EXPECT_EQ(o.lift_guard_s, kLiftGuardRange.hi);
  EXPECT_EQ(o.lift_guard_margin, kLiftGuardMarginRange.lo);
  EXPECT_EQ(o.attitude_gain, kAttitudeGainRange.lo);
  EXPECT_EQ(o.gravity_com_rate, kGravityComRateRange.hi);
}

TEST(ControllerFile, TheQuadrupedsRoughGroundControllerIsShippedAndFoundByName) {
  ControllerOptions byPath, byName, byStem;
  applyControllerFile(kResources + "/controllers/quadruped_rough.yaml", byPath);
  EXPECT_EQ(byPath.edr_inhibition, EdrInhibitionRule::Corner);
  EXPECT_EQ(byPath.lift_guard_s, 1.0);
  EXPECT_EQ(byPath.lift_guard_margin, ControllerOptions{}.lift_guard_margin);
  EXPECT_EQ(byPath.attitude_gain, 0.0);
  EXPECT_EQ(byPath.gravity_com_rate, 2.0);
  applyControllerFile("quadruped_rough.yaml", byName);
  applyControllerFile("quadruped_rough", byStem);
  for (const ControllerOptions* o : {&byName, &byStem}) {
    EXPECT_EQ(o->edr_inhibition, byPath.edr_inhibition);
    EXPECT_EQ(o->lift_guard_s, byPath.lift_guard_s);
    EXPECT_EQ(o->attitude_gain, byPath.attitude_gain);
    EXPECT_EQ(o->gravity_com_rate, byPath.gravity_com_rate);
  }
  // A path is taken as it is: no shipped file stands in for a missing one.
  EXPECT_EQ(controllerFilePath("./quadruped_rough.yaml"), "./quadruped_rough.yaml");
}

TEST(ControllerFile, BadFilesNameTheFileTheLineAndTheField) {
  const struct {
    const char* text;
    const char* expected;
  } cases[] = {
      {"edr_inhibition: corner\nattitude_gain: 1.5\n",
       "c.yaml:2: field 'attitude_gain': must be a number from 0 to 1"},
      {"lift_guard_s: -1\n", "c.yaml:1: field 'lift_guard_s': must be a number from 0 to 10"},
      {"lift_guard_margin: 0.5\n", "field 'lift_guard_margin': must be a number from -0.1 to 0.2"},
      {"gravity_com_rate: 21\n", "field 'gravity_com_rate': must be a number from 0 to 20"},
      {"gravity_com_rate: .inf\n", "field 'gravity_com_rate': '.inf' is not a number"},
      {"attitude_gain: half\n", "field 'attitude_gain': 'half' is not a number"},
      {"edr_inhibition: diagonal\n",
       "field 'edr_inhibition': must be axes or corner, got 'diagonal'"},
      {"\nlift_guard: 1\n", "c.yaml:2: unknown field 'lift_guard'"},
      {"- 1\n- 2\n", "expected a map of the controller's options"},
  };
  for (const auto& c : cases) {
    ControllerOptions o;
    const std::string e =
        errorOf([&] { applyControllerYaml(YamlNode::loadString(c.text, "c.yaml"), o); });
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.text << " -> " << e;
  }
  // A file that is not there or is not YAML is named.
  const fs::path dir = fs::temp_directory_path() / "ebba_controller_file";
  fs::create_directories(dir);
  const std::string broken = (dir / "broken.yaml").string();
  std::ofstream(broken) << "attitude_gain: [0, \n";
  ControllerOptions o;
  EXPECT_NE(errorOf([&] { applyControllerFile(broken, o); }).find(broken), std::string::npos);
  const std::string missing = (dir / "missing.yaml").string();
  EXPECT_NE(errorOf([&] { applyControllerFile(missing, o); }).find(missing), std::string::npos);
  EXPECT_NE(
      errorOf([&] { applyControllerFile("no_such_controller", o); }).find("no_such_controller"),
      std::string::npos);
  fs::remove_all(dir);
  // A refused map changes nothing, not even the keys before the bad one.
  ControllerOptions kept;
  errorOf([&] {
    applyControllerYaml(
        YamlNode::loadString("edr_inhibition: corner\nlift_guard_s: 1\nattitude_gain: 2\n",
                             "c.yaml"),
        kept);
  });
  EXPECT_EQ(kept.edr_inhibition, EdrInhibitionRule::Axes);
  EXPECT_EQ(kept.lift_guard_s, ControllerOptions{}.lift_guard_s);
}

}  // namespace
}  // namespace ebba::control
