// `ebba kb generate` (thesis 4.4.2, automated behavior evaluation): the behavior grid, the
// procedural scenes, the tagging of one evaluated pair, and a parallel run that, interrupted
// (SIGKILL, SIGTERM) and resumed, stores exactly what an uninterrupted run stores.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "adaptation/knowledge_base.h"
#include "app/generation/behavior_generator.h"
#include "app/generation/knowledge_generation.h"
#include "app/generation/scenario_generator.h"
#include "app/station/experience_recorder.h"
#include "app/station/scenario.h"
#include "cli_run.h"
#include "core/input_error.h"
#include "core/resources.h"
#include "generation_test_util.h"

namespace fs = std::filesystem;
using namespace ebba;
using namespace ebba::app;

namespace {

control::BehaviorSchema schemaOf(const std::string& robot) {
  return control::BehaviorSchema::fromRobot(*loadScenario(robot, "flat").robot);
}

BehaviorGenerator grid(const std::string& text, const std::string& robot = "quadruped") {
  return BehaviorGenerator::fromYaml(YamlNode::loadString(text, "grid.yaml"), schemaOf(robot));
}

// The InputError's line for a bad document, or -1 if it did not throw.
template <typename F>
int errorLine(F f, std::string* message = nullptr) {
  try {
    f();
  } catch (const InputError& e) {
    if (message) *message = e.what();
    return e.line();
  }
  return -1;
}

fs::path tmpDir() {
  static const fs::path dir = test::processTmpDir("ebba_test_gen_");
  return dir;
}

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = tmpDir() / name;
  std::ofstream(p) << text;
  return p.string();
}

using test::readText;

std::string freshLibrary(const std::string& name) {
  const std::string p = (tmpDir() / name).string();
  for (const char* s : {"", "-wal", "-shm", ".generate-done", ".generate-lock"}) fs::remove(p + s);
  return p;
}

const char* kGrid3x3 =
    "parameters:\n"
    "  step_length_z: {range: [0.06, 0.1], values: 3}\n"
    "  body_shift_z: {range: [0.41, 0.43], values: 3}\n"
    "  step_base_x: {values: [0.52, 0.55, 0.58]}\n"
    "velocity: [0.06, 0, 0]\n";

}  // namespace

TEST(GenerateGrid, ThreeParametersTimesThreeValuesGive27Behaviors) {
  const BehaviorGenerator g = grid(kGrid3x3);
  ASSERT_EQ(g.count(), 27u);
  const auto bs = g.behaviors(0);
  std::set<std::array<double, control::kBehaviorSize>> distinct;
  for (const auto& b : bs) distinct.insert(b.values);
  EXPECT_EQ(distinct.size(), 27u);
  using control::Param;
  // Document order, the last parameter fastest.
  EXPECT_DOUBLE_EQ(bs[0][Param::step_length_z], 0.06);
  EXPECT_DOUBLE_EQ(bs[0][Param::step_base_x], 0.52);
  EXPECT_DOUBLE_EQ(bs[1][Param::step_base_x], 0.55);
  EXPECT_DOUBLE_EQ(bs[3][Param::body_shift_z], 0.42);
  EXPECT_DOUBLE_EQ(bs[26][Param::step_length_z], 0.1);
  EXPECT_DOUBLE_EQ(bs[9][Param::step_length_z], 0.08);
  // The velocity sets the step length from the inverse of eq. 3.9; the rest keep defaults.
  const auto schema = schemaOf("quadruped");
  for (const auto& b : bs) {
    EXPECT_NEAR(control::theoreticalVelocity(b).vx, 0.06, 1e-9);
    EXPECT_EQ(b[Param::t_cycle], schema.limits(Param::t_cycle).def);
  }
}

TEST(GenerateGrid, NoiseIsSeededAndStaysWithinTheLimits) {
  // Values at the limits with 50% noise: clamping must keep every value inside.
  const std::string text =
      "parameters:\n"
      "  t_cycle: {range: [2, 8], values: 3}\n"
      "  phase_shift: {values: [0.2, 1.0]}\n"
      "  body_shift_x: {values: [-0.06]}\n"
      "noise: 0.5\n";
  const BehaviorGenerator g = grid(text);
  const auto schema = schemaOf("quadruped");
  const auto a = g.behaviors(7), b = g.behaviors(7), c = g.behaviors(8);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  int moved = 0;
  const auto exact = grid(std::string(text).replace(text.find("0.5\n"), 3, "0")).behaviors(7);
  for (size_t i = 0; i < a.size(); ++i) {
    for (int p = 0; p < control::kBehaviorSize; ++p) {
      EXPECT_GE(a[i][p], schema.limits(p).min);
      EXPECT_LE(a[i][p], schema.limits(p).max);
      // Noise at most 50% of the range (t_cycle: 6 s, phase_shift: 0.8).
      if (p == static_cast<int>(control::Param::t_cycle)) {
        EXPECT_LE(std::fabs(a[i][p] - exact[i][p]), 3.0 + 1e-12);
      }
      if (a[i][p] != exact[i][p]) ++moved;
    }
  }
  EXPECT_GE(moved, 6);
  // A behavior does not depend on what else is generated.
  EXPECT_EQ(g.behavior(4, 7), a[4]);
}

// A list of velocities: every combination of values at each of them, the first velocity's
// behaviors first and identical to those of a grid with that velocity alone; the same
// combination has the same noise at every velocity, its step lengths follow eq. 3.9 for each.
TEST(GenerateGrid, AListOfVelocitiesGivesEveryBehaviorAtEach) {
  const std::string base =
      "parameters:\n"
      "  t_cycle: {range: [2, 8], values: 3}\n"
      "  phase_shift: {values: [0.2, 1.0]}\n"
      "noise: 0.1\n";
  const BehaviorGenerator both = grid(base + "velocity: [[0.06, 0, 0], [0.12, 0, 0]]\n");
  const BehaviorGenerator slow = grid(base + "velocity: [0.06, 0, 0]\n");
  const BehaviorGenerator fast = grid(base + "velocity: [0.12, 0, 0]\n");
  ASSERT_EQ(both.count(), 12u);
  ASSERT_EQ(slow.count(), 6u);
  using control::Param;
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(both.behavior(i, 3), slow.behavior(i, 3)) << i;
    EXPECT_EQ(both.behavior(6 + i, 3), fast.behavior(i, 3)) << i;
    EXPECT_EQ(both.behavior(6 + i, 3)[Param::t_cycle], both.behavior(i, 3)[Param::t_cycle]);
    // eq. 3.9's step for each velocity, clamped to the 0.25 m limit at the longest cycles.
    for (const auto& [b, v] :
         {std::pair{both.behavior(i, 3), 0.06}, {both.behavior(6 + i, 3), 0.12}}) {
      EXPECT_NEAR(b[Param::step_length_x],
                  std::min(0.25, v * (1.0 - control::effectiveShift(b)) * b[Param::t_cycle]),
                  1e-12);
    }
    EXPECT_GT(both.behavior(6 + i, 3)[Param::step_length_x],
              both.behavior(i, 3)[Param::step_length_x] - 1e-12);
  }
  std::string msg;
  EXPECT_EQ(errorLine([&] { grid(base + "velocity: [[0.06, 0, 0], [0.12, 0]]\n"); }, &msg), 5);
  EXPECT_EQ(errorLine([&] { grid(base + "velocity: []\n"); }, &msg), 5);
}

TEST(GenerateGrid, MistakesNameTheFileAndLine) {
  std::string msg;
  EXPECT_EQ(
      errorLine([] { grid("parameters:\n  t_cycle: {values: [3]}\n  t_cylce: {values: [2]}\n"); },
                &msg),
      3);
  EXPECT_NE(msg.find("grid.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t_cylce"), std::string::npos) << msg;
  EXPECT_EQ(errorLine([] { grid("parameters:\n  t_cycle: {range: [1, 4], values: 3}\n"); }, &msg),
            2);  // 1 s is below the quadruped's t_cycle limit
  EXPECT_NE(msg.find("limits"), std::string::npos) << msg;
  EXPECT_EQ(errorLine([] { grid("parameters:\n  t_cycle: {range: [4, 2], values: 3}\n"); }), 2);
  EXPECT_EQ(errorLine([] { grid("parameters:\n  t_cycle: {range: [2, 4]}\n"); }), 2);
  EXPECT_EQ(errorLine([] { grid("parameters:\n  t_cycle: {values: [2]}\nnoise: 2\n"); }), 3);
  EXPECT_EQ(errorLine([] { grid("parameters:\n  t_cycle: {values: [2]}\nspeed: 2\n"); }, &msg), 3);
  EXPECT_NE(msg.find("speed"), std::string::npos) << msg;
  EXPECT_EQ(errorLine([] {
              grid(
                  "parameters:\n  t_cycle: {values: [2]}\n  step_length_x: {values: [0.1]}\n"
                  "velocity: [0.1, 0, 0]\n");
            }),
            3);
  EXPECT_EQ(errorLine([] { grid("parameters:\n  t_cycle: {values: [2]}\nbase: nope.yaml\n"); }), 3);
  EXPECT_GT(errorLine([] { grid("noise: 0.1\n"); }), -1);
  // Hard limits: the fuzzer's input (a count of 439,917,609 values) and its kin stop at once.
  EXPECT_EQ(errorLine(
                [] {
                  grid(
                      "parameters:\n  t_cycle: {range: [2.5, 3.0], values: "
                      "000000000000000000439917609}\n");
                },
                &msg),
            2);
  EXPECT_NE(msg.find("at most 1000 values"), std::string::npos) << msg;
  std::string many = "parameters:\n  t_cycle: {values: [";
  for (int i = 0; i < 1001; ++i) many += (i ? ", " : "") + std::to_string(2.0 + i * 0.001);
  EXPECT_EQ(errorLine([&] { grid(many + "]}\n"); }, &msg), 2);
  EXPECT_NE(msg.find("at most 1000 values"), std::string::npos) << msg;
  EXPECT_EQ(errorLine(
                [] {
                  grid(
                      "parameters:\n  t_cycle: {range: [2, 4], values: 1000}\n"
                      "  phase_shift: {range: [0.2, 1], values: 1000}\n"
                      "  step_length_z: {range: [0.04, 0.2], values: 2}\n");
                },
                &msg),
            4);
  EXPECT_NE(msg.find("more than 1000000 behaviors"), std::string::npos) << msg;
  EXPECT_EQ(
      errorLine([] { grid("parameters:\n  t_cycle: {values: [2]}\nwarmup_cycles: 1000000000\n"); }),
      3);
  // A base name no file system can look up (the fuzzer's: too long for a path) is a missing
  // preset at its line, not a filesystem_error without file and line.
  EXPECT_EQ(
      errorLine(
          [] {
            grid("parameters:\n  t_cycle: {values: [2]}\nbase: " + std::string(5000, 'q') + "\n");
          },
          &msg),
      3);
  EXPECT_NE(msg.find("no preset file"), std::string::npos) << msg;
}

TEST(GenerateScenarios, ShippedScenesExpandToValidNamedTracks) {
  const ScenarioGenerator s =
      ScenarioGenerator::load(resourceRoot() + "/generation/scenarios.yaml");
  std::vector<std::string> names;
  for (const auto& sc : s.scenes()) names.push_back(sc.name);
  const std::vector<std::string> expected = {"flat",         "slope5",       "slope10",
                                             "slope15",      "step0.05",     "step0.1",
                                             "rough0.04-s1", "rough0.04-s2", "blocks0.02-0.08-s1"};
  EXPECT_EQ(names, expected);
  for (size_t i = 0; i < s.count(); ++i) {
    const auto t = s.track(i);
    EXPECT_EQ(t->name, names[i]);
    EXPECT_EQ(t->elements.size(), i == 0 ? 0u : 1u) << names[i];
    EXPECT_TRUE(t->bounds.contains(t->start.x, t->start.y));
    EXPECT_GE(t->pathLength(), s.length() - 1e-9);
  }
  // The seeds give different rough fields.
  const auto t1 = s.track(6), t2 = s.track(7);
  const auto& h1 = std::get<sim::HeightfieldElement>(t1->elements[0].shape);
  const auto& h2 = std::get<sim::HeightfieldElement>(t2->elements[0].shape);
  EXPECT_NE(h1.heights, h2.heights);
  // Every shipped scenarios file loads.
  for (const char* f : {"flat.yaml", "scenarios.yaml"}) {
    EXPECT_NO_THROW(ScenarioGenerator::load(resourceRoot() + "/generation/" + f)) << f;
  }
}

// The standard knowledge bases' scenes (resources/generation/obstacles.yaml): one obstacle per
// scene, other friction named as such, and a cross slope the hexapod stands and walks on.
TEST(GenerateScenarios, ObstacleScenesIncludeCrossSlopesAndLowFriction) {
  const ScenarioGenerator s =
      ScenarioGenerator::load(resourceRoot() + "/generation/obstacles.yaml");
  std::vector<std::string> names;
  for (const auto& sc : s.scenes()) names.push_back(sc.name);
  const std::vector<std::string> expected = {
      "flat",         "slope5",    "slope10",           "slope15",
      "slope20",      "slope25",   "slope30",           "slope35",
      "descent10",    "descent20", "descent35",         "step0.05",
      "step0.1",      "step0.15",  "blocks0.02-0.1-s1", "blocks0.02-0.1-s2",
      "cross10",      "cross20",   "rough0.05-s1",      "flat-mu0.4",
      "slope10-mu0.5"};
  EXPECT_EQ(names, expected);
  const auto lowMu = s.track(19);
  EXPECT_DOUBLE_EQ(lowMu->ground.mu, 0.4);
  const auto cross = s.track(17);
  ASSERT_EQ(cross->elements.size(), 1u);
  const auto& box = std::get<sim::BoxElement>(cross->elements[0].shape);
  EXPECT_DOUBLE_EQ(box.roll_deg, 20.0);
  // The robot starts on the rolled plane and walks along it without a fall.
  const std::string file =
      (fs::temp_directory_path() / ("ebba_cross20_" + std::to_string(::getpid()) + ".yaml"))
          .string();
  std::ofstream(file, std::ios::trunc) << s.scenes()[17].track_yaml;
  const std::string report = file + ".json";
  ASSERT_EQ(std::system((std::string(EBBA_CLI) + " walk --robot hexapod --track " + file +
                         " --velocity 0.08,0,0 --duration 12 --report " + report + " > /dev/null")
                            .c_str()),
            0);
  std::ifstream in(report);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["falls"].get<int>(), 0) << j.dump();
  EXPECT_GT(j["distance_m"].get<double>(), 0.5) << j.dump();
  fs::remove(file);
  fs::remove(report);
}

// A descent scene: the robot starts on a platform and walks down a ramp of the angle, so that
// its experiences carry the descent's context (slope_x negative, thesis 3.5), which the
// upward slopes never give.
TEST(GenerateScenarios, DescentScenesGiveTheContextOfGroundFallingAhead) {
  GenerationOptions o;
  o.robot = "hexapod";
  o.grid_file = writeFile("ebba_gen_descent_grid.yaml",
                          "parameters:\n  t_cycle: {values: [2]}\nvelocity: [0.08, 0, 0]\n"
                          "evaluation_s: 16\n");
  o.scenarios_file = writeFile("ebba_gen_descent_scenes.yaml",
                               "length: 8\nscenarios:\n  - {kind: descent, angles_deg: [20], "
                               "approach: 0.3}\n");
  o.library = freshLibrary("ebba_gen_descent.ebba");
  const KnowledgeGeneration gen(o);
  ASSERT_EQ(gen.units().size(), 1u);
  const ScenarioGenerator scenes = ScenarioGenerator::load(o.scenarios_file);
  EXPECT_EQ(scenes.scenes()[0].name, "descent20");
  // track() makes the track each time: hold it while its elements are read (ASan found the
  // reference into a temporary's elements).
  const std::shared_ptr<const sim::TrackSpec> track = scenes.track(0);
  ASSERT_EQ(track->elements.size(), 2u);  // the platform and the ramp down from it
  const auto& ramp = std::get<sim::RampElement>(track->elements[1].shape);
  EXPECT_DOUBLE_EQ(ramp.angle_deg, 20.0);
  EXPECT_DOUBLE_EQ(ramp.yaw_deg, 180.0);
  const PairResult r = gen.evaluate(gen.units()[0]);
  EXPECT_FALSE(r.tipped || r.diverged || r.aborted || r.left_scene);
  ASSERT_GE(r.experiences.size(), 2u);
  // The cycles on the ramp see it falling at its angle; none sees ground rising.
  double steepest = 0.0;
  for (const auto& e : r.experiences) {
    const double slope = e.z[0];
    EXPECT_LT(slope, 2.0) << "slope_x " << slope;
    steepest = std::min(steepest, slope);
  }
  EXPECT_NEAR(steepest, -20.0, 2.0);
}

TEST(GenerateScenarios, MistakesNameTheFileAndLine) {
  auto load = [](const std::string& text) {
    return ScenarioGenerator::fromYaml(YamlNode::loadString(text, "scenes.yaml"));
  };
  std::string msg;
  EXPECT_EQ(errorLine([&] { load("scenarios:\n  - {kind: flat}\n  - {kind: cliff}\n"); }, &msg), 3);
  EXPECT_NE(msg.find("scenes.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cliff"), std::string::npos) << msg;
  EXPECT_EQ(errorLine([&] { load("scenarios:\n  - kind: slope\n    angles_deg: [5, 70]\n"); }), 3);
  EXPECT_EQ(errorLine([&] { load("scenarios:\n  - {kind: step, heights: [0.1], hight: 1}\n"); }),
            2);
  EXPECT_EQ(errorLine([&] { load("scenarios:\n  - {kind: flat}\n  - {kind: flat}\n"); }, &msg), 3);
  EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
  EXPECT_EQ(errorLine([&] { load("scenarios:\n  - {kind: rough, seeds: [1]}\n"); }), 2);
  EXPECT_EQ(errorLine([&] { load("length: 1\nscenarios:\n  - {kind: flat}\n"); }), 1);
  EXPECT_EQ(errorLine([&] { load("scenarios: []\n"); }), 1);
}

TEST(Generate, OnePairIsTaggedAndKeyed) {
  GenerationOptions o;
  o.robot = "quadruped";
  o.grid_file = writeFile("ebba_gen_one_grid.yaml",
                          "parameters:\n  t_cycle: {values: [2, 2.5]}\nvelocity: [0.05, 0, 0]\n"
                          "evaluation_s: 8\n");
  o.scenarios_file = writeFile("ebba_gen_one_scenes.yaml",
                               "length: 4\nscenarios:\n  - {kind: flat}\n  - {kind: slope, "
                               "angles_deg: [10]}\n");
  o.library = freshLibrary("ebba_gen_one.ebba");
  o.label = "walk";
  const KnowledgeGeneration gen(o);
  ASSERT_EQ(gen.units().size(), 4u);
  std::set<std::string> keys;
  for (const auto& u : gen.units()) keys.insert(u.key);
  EXPECT_EQ(keys.size(), 4u);
  EXPECT_EQ(gen.units()[1].behavior, 0u);
  EXPECT_EQ(gen.units()[1].scene, 1u);
  EXPECT_EQ(gen.units()[1].key.rfind("gen:walk:", 0), 0u) << gen.units()[1].key;
  // The same content gives the same keys (what resuming relies on).
  EXPECT_EQ(KnowledgeGeneration(o).units()[3].key, gen.units()[3].key);
  const PairResult r = gen.evaluate(gen.units()[0]);
  EXPECT_FALSE(r.tipped || r.diverged || r.aborted || r.left_scene);
  ASSERT_GE(r.experiences.size(), 2u);
  for (const auto& e : r.experiences) {
    EXPECT_EQ(e.selection, adaptation::Selection::Auto);
    EXPECT_EQ(e.operator_name, "generator");
    EXPECT_EQ(e.label, "walk");
    EXPECT_EQ(e.session, gen.units()[0].key);
    EXPECT_EQ(e.track, "flat");
    EXPECT_DOUBLE_EQ(e.b[control::Param::t_cycle], 2.0);
  }
  // Committed pairs are done: one with experiences in the library, one without in the sidecar.
  {
    auto lib = ExperienceRecorder::openOrCreate(o.library, "quadruped");
    gen.commit(lib, gen.units()[0], r);
    gen.commit(lib, gen.units()[3], PairResult{});
    EXPECT_EQ(lib.experienceCount([] {
      adaptation::ExperienceFilter f;
      f.setup = "sim";
      return f;
    }()),
              static_cast<std::int64_t>(r.experiences.size()));
  }
  const auto done = gen.doneKeys();
  EXPECT_EQ(done, (std::set<std::string>{gen.units()[0].key, gen.units()[3].key}));
  EXPECT_EQ(readText(gen.sidecarPath()), gen.units()[3].key + "\n");
}

// The physics reach the key where they are not the default: a pair walked with the warm start,
// other sweeps or another velocity loop is not the pair walked with the default physics, and
// the default physics keep the keys generated libraries have (resuming them relies on it).
TEST(Generate, PhysicsOtherThanTheDefaultReachThePairsKey) {
  GenerationOptions o;
  o.robot = "quadruped";
  o.grid_file = writeFile("ebba_gen_phys_grid.yaml",
                          "parameters:\n  t_cycle: {values: [3]}\nvelocity: [0.05, 0, 0]\n"
                          "evaluation_s: 8\n");
  o.scenarios_file =
      writeFile("ebba_gen_phys_scenes.yaml", "length: 4\nscenarios:\n  - {kind: flat}\n");
  o.library = freshLibrary("ebba_gen_phys.ebba");
  const std::string key = KnowledgeGeneration(o).units().at(0).key;
  // (Before the default attitude gain went from 0.25 to 0, whose pairs are other pairs:
  // "gen:auto:05e10efb6f954ede:flat".)
  EXPECT_EQ(key, "gen:auto:e1efc5f4db7417db:flat");
  std::set<std::string> keys{key};
  for (auto change : std::vector<std::function<void(sim::PhysicsParams&)>>{
           [](sim::PhysicsParams& p) { p.iterations = 10; },
           [](sim::PhysicsParams& p) { p.step_s = 0.002; },
           [](sim::PhysicsParams& p) { p.servo_damping = 30; },
           [](sim::PhysicsParams& p) {
             p.servo_damping = 30;
             p.warm_start = true;
           },
           [](sim::PhysicsParams& p) { p.stepper = sim::Stepper::Exact; },
           [](sim::PhysicsParams& p) { p.sor_w = 1.0; },
           [](sim::PhysicsParams& p) { p.sweep_order = sim::SweepOrder::Trunk; }}) {
    GenerationOptions g = o;
    sim::PhysicsParams p;
    change(p);
    g.physics = p;
    keys.insert(KnowledgeGeneration(g).units().at(0).key);
  }
  EXPECT_EQ(keys.size(), 8u);
  // A setting added later adds nothing at its default: a library generated with the warm start
  // before the sweep order existed keeps its keys.
  GenerationOptions warm = o;
  warm.physics = sim::PhysicsParams{};
  warm.physics->servo_damping = 30;
  warm.physics->warm_start = true;
  EXPECT_EQ(KnowledgeGeneration(warm).units().at(0).key,
            "gen:auto:78fa95591cf9d1ce:flat");  // with 0.25: 7c9a1e37e43405cd
  // Unset, the physics are the robot's own (robot.yaml): the quadruped's are the rigid setting,
  // the hexapod's its measured fast one, whose pairs are other pairs than the rigid setting's.
  GenerationOptions rigid = o;
  rigid.physics = sim::PhysicsParams{};
  EXPECT_EQ(KnowledgeGeneration(rigid).units().at(0).key, key);
  GenerationOptions hex = o;
  hex.robot = "hexapod";
  const KnowledgeGeneration own(hex);
  EXPECT_TRUE(own.options().physics->warm_start);
  EXPECT_EQ(own.options().physics->iterations, 10);
  hex.physics = sim::robotPhysics(*loadScenario("hexapod", "flat").robot);
  EXPECT_EQ(KnowledgeGeneration(hex).units().at(0).key, own.units().at(0).key);
  hex.physics = sim::PhysicsParams{};
  EXPECT_NE(KnowledgeGeneration(hex).units().at(0).key, own.units().at(0).key);
}

// The controller options beyond the thesis (the corner rule, the lift guard) reach every pair's
// walk and its key: a library generated with them is not resumed by a run without them, and
// the thesis' controller keeps the keys it had before the options existed.
TEST(Generate, ControllerOptionsReachEveryPairAndItsKey) {
  GenerationOptions o;
  o.robot = "quadruped";
  o.grid_file = writeFile("ebba_gen_ctrl_grid.yaml",
                          "parameters:\n  t_cycle: {values: [3]}\nvelocity: [0.05, 0, 0]\n"
                          "evaluation_s: 14\n");
  o.scenarios_file = writeFile("ebba_gen_ctrl_scenes.yaml",
                               "length: 4\nscenarios:\n  - {kind: slope, angles_deg: [15]}\n");
  o.library = freshLibrary("ebba_gen_ctrl.ebba");
  const KnowledgeGeneration thesis(o);
  GenerationOptions g = o;
  g.control.edr_inhibition = control::EdrInhibitionRule::Corner;
  g.control.lift_guard_s = 1.0;
  const KnowledgeGeneration guarded(g);
  ASSERT_EQ(thesis.units().size(), 1u);
  ASSERT_EQ(guarded.units().size(), 1u);
  EXPECT_NE(thesis.units()[0].key, guarded.units()[0].key);
  EXPECT_EQ(KnowledgeGeneration(g).units()[0].key, guarded.units()[0].key);
  // Options equal to the thesis' controller are no change of content.
  GenerationOptions same = o;
  same.control.lift_guard_s = 0.0;
  EXPECT_EQ(KnowledgeGeneration(same).units()[0].key, thesis.units()[0].key);
  // The feedback gains are part of the key where they differ from the defaults.
  GenerationOptions gains = g;
  gains.control.attitude_gain = 0.5;
  EXPECT_NE(KnowledgeGeneration(gains).units()[0].key, guarded.units()[0].key);
  gains.control.attitude_gain = g.control.attitude_gain;
  gains.control.gravity_com_rate = 2.0;
  EXPECT_NE(KnowledgeGeneration(gains).units()[0].key, guarded.units()[0].key);
  // The pair walks with them: on the 15 deg slope the walks differ.
  const PairResult a = thesis.evaluate(thesis.units()[0]);
  const PairResult b = guarded.evaluate(guarded.units()[0]);
  ASSERT_FALSE(a.experiences.empty());
  ASSERT_FALSE(b.experiences.empty());
  bool differ = a.experiences.size() != b.experiences.size();
  for (size_t i = 0; !differ && i < a.experiences.size(); ++i) {
    differ = a.experiences[i].p != b.experiences[i].p;
  }
  EXPECT_TRUE(differ);
  // The CLI names a bad option.
  const CliResult r =
      runCli("kb generate --robot quadruped --grid " + o.grid_file + " --scenarios " +
             o.scenarios_file + " --library " + o.library + " --edr-inhibition diagonal");
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("--edr-inhibition must be axes or corner"), std::string::npos) << r.out;
}

namespace {

// Starts `ebba kb generate ...` in its own process group; stdout/stderr to `log`.
pid_t startCli(const std::string& args, const std::string& log) {
  const std::string cmd =
      std::string("exec ") + EBBA_CLI + " kb generate " + args + " > " + log + " 2>&1";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

int waitExit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WEXITSTATUS(status);
}

// Experiences per session (pair) in a library.
std::map<std::string, int> perSession(const std::string& lib) {
  std::map<std::string, int> n;
  if (!fs::exists(lib)) return n;
  // The generator may have created the file but not yet committed its schema (the creating
  // transaction's fsync takes long on a busy disk): polled then, the library is still empty.
  std::optional<adaptation::BehaviorLibrary> opened;
  try {
    opened.emplace(adaptation::BehaviorLibrary::open(lib));
  } catch (const InputError& e) {
    if (std::string(e.what()).find("no such table: meta") == std::string::npos) throw;
    return n;
  }
  const auto& l = *opened;
  adaptation::ExperienceFilter f;
  f.setup = "sim";
  for (const auto& e : l.experiences(f)) ++n[e.session];
  return n;
}

// Waits until the library holds at least `pairs` pairs (or the run ended).
void waitForPairs(const std::string& lib, size_t pairs, pid_t pid) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(90);
  while (std::chrono::steady_clock::now() < until) {
    try {
      if (perSession(lib).size() >= pairs) return;
    } catch (const InputError&) {
      // The run is still creating the library (its schema is not committed yet).
    }
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace

TEST(Generate, InterruptedAndResumedRunStoresWhatAnUninterruptedRunStores) {
  // 3 parameters x 3 values over 3 scenes = 81 pairs, about 2 experiences each.
  const std::string gridFile =
      writeFile("ebba_gen_grid.yaml",
                std::string(kGrid3x3) + "noise: 0.1\nevaluation_s: 6\nwarmup_cycles: 0\n");
  // t_cycle 2 s: 3 cycles in 6 s; the Station discards the first (it starts from standing).
  std::ofstream(gridFile, std::ios::app)
      << "base: " << writeFile("ebba_gen_base.yaml", "t_cycle: 2\n") << "\n";
  const std::string scenes =
      writeFile("ebba_gen_scenes.yaml",
                "length: 4\nscenarios:\n  - {kind: flat}\n  - {kind: slope, angles_deg: [10]}\n"
                "  - {kind: rough, amplitude: 0.03, seeds: [1]}\n");
  const std::string libA = freshLibrary("ebba_gen_a.ebba"), libB = freshLibrary("ebba_gen_b.ebba");
  const std::string common =
      "--robot quadruped --grid " + gridFile + " --scenarios " + scenes + " --jobs 2 --seed 3 ";
  const std::string logA = (tmpDir() / "ebba_gen_a.log").string();
  const std::string logB = (tmpDir() / "ebba_gen_b.log").string();

  // Interrupted twice: SIGKILL of the whole process group (a crash), then SIGTERM (clean stop).
  pid_t b = startCli(common + "--library " + libB, logB);
  waitForPairs(libB, 6, b);
  ::kill(-b, SIGKILL);
  EXPECT_EQ(waitExit(b), 128 + SIGKILL);
  const size_t afterKill = perSession(libB).size();
  EXPECT_GE(afterKill, 6u);
  EXPECT_LT(afterKill, 81u);
  b = startCli(common + "--library " + libB, logB);
  waitForPairs(libB, afterKill + 6, b);
  ::kill(b, SIGTERM);
  EXPECT_EQ(waitExit(b), 130) << readText(logB);
  EXPECT_NE(readText(logB).find("interrupted"), std::string::npos) << readText(logB);
  EXPECT_GT(perSession(libB).size(), afterKill);

  // Meanwhile an uninterrupted run into another library (both run on the two cores).
  const pid_t a = startCli(common + "--library " + libA, logA);
  b = startCli(common + "--library " + libB, logB);
  ASSERT_EQ(waitExit(a), 0) << readText(logA);
  ASSERT_EQ(waitExit(b), 0) << readText(logB);
  const std::string outA = readText(logA), outB = readText(logB);
  EXPECT_NE(outA.find("left"), std::string::npos) << outA;  // progress with the time left
  EXPECT_NE(outB.find("were done before"), std::string::npos) << outB;

  const auto nA = perSession(libA), nB = perSession(libB);
  int totalA = 0, totalB = 0;
  for (const auto& [s, n] : nA) totalA += n;
  for (const auto& [s, n] : nB) totalB += n;
  EXPECT_GE(totalA, 81);
  EXPECT_EQ(totalA, totalB);
  // The same pairs with the same number of experiences each: none stored twice.
  EXPECT_EQ(nA, nB);
  auto sidecar = [](const std::string& lib) {
    std::multiset<std::string> lines;
    std::ifstream in(lib + ".generate-done");
    for (std::string l; std::getline(in, l);) lines.insert(l);
    return lines;
  };
  const auto sideA = sidecar(libA), sideB = sidecar(libB);
  EXPECT_EQ(std::set<std::string>(sideB.begin(), sideB.end()).size(), sideB.size());
  EXPECT_EQ(sideA, sideB);
  EXPECT_EQ(nA.size() + sideA.size(), 81u);
  for (const auto& s : sideA) EXPECT_EQ(nA.count(s), 0u) << s;

  // A run over a complete library evaluates nothing.
  const std::string logC = (tmpDir() / "ebba_gen_c.log").string();
  ASSERT_EQ(waitExit(startCli(common + "--library " + libB, logC)), 0);
  EXPECT_NE(readText(logC).find("generated 0 experiences in 0 pairs"), std::string::npos)
      << readText(logC);
  EXPECT_EQ(perSession(libB), nB);
}

namespace {

// The worker processes of `parent` (children whose command is the ebba binary).
std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> kids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), {});
    const auto close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) kids.push_back(static_cast<pid_t>(std::stol(name)));
  }
  return kids;
}

}  // namespace

TEST(Generate, AKilledWorkerMakesItsPairFailedAndTheRunExitNonZero) {
  const std::string gridFile =
      writeFile("ebba_gen_kill_grid.yaml",
                "parameters:\n  t_cycle: {values: [2, 2.25, 2.5, 2.75, 3, 3.25]}\n"
                "velocity: [0.05, 0, 0]\nevaluation_s: 4\nwarmup_cycles: 0\n");
  const std::string scenes =
      writeFile("ebba_gen_kill_scenes.yaml", "length: 4\nscenarios:\n  - {kind: flat}\n");
  const std::string lib = freshLibrary("ebba_gen_kill.ebba");
  const std::string log = (tmpDir() / "ebba_gen_kill.log").string();
  const std::string args = "--robot quadruped --grid " + gridFile + " --scenarios " + scenes +
                           " --jobs 2 --library " + lib;
  const pid_t pid = startCli(args, log);
  waitForPairs(lib, 1, pid);
  std::vector<pid_t> workers;
  for (int i = 0; i < 50 && workers.empty(); ++i) {
    workers = childrenOf(pid);
    if (workers.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(workers.empty()) << readText(log);
  ::kill(workers.front(), SIGKILL);
  EXPECT_EQ(waitExit(pid), 4) << readText(log);
  const std::string out = readText(log);
  EXPECT_NE(out.find("ended while evaluating pair"), std::string::npos) << out;
  EXPECT_EQ(out.find(", 0 failed)"), std::string::npos) << out;
  EXPECT_LT(perSession(lib).size() + 0u, 6u);
  // The failed pair is not done: a rerun evaluates it and completes the grid.
  EXPECT_EQ(waitExit(startCli(args, log)), 0) << readText(log);
  size_t sidecar = 0;
  {
    std::ifstream in(lib + ".generate-done");
    for (std::string l; std::getline(in, l);) ++sidecar;
  }
  EXPECT_EQ(perSession(lib).size() + sidecar, 6u) << readText(log);
}
