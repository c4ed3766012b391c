// The autonomous mode (thesis 5.3): a knowledge base recorded by scripted operators lets the
// case-based configurator drive the hexapod over the DRC track; the run is scored (5.3.1).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

#include "core/resources.h"

namespace fs = std::filesystem;

namespace {

// A folder of this test process: the fixed names below never meet those of a concurrent test
// run of another checkout (which would add its experiences to these libraries).
fs::path tmpDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("ebba_test_auto_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

int sh(const std::string& cmd) {
  return std::system(cmd.c_str());
}

}  // namespace

TEST(Autonomous, CaseBasedRunOverDrcFromOperatorKnowledge) {
  const std::string lib = (tmpDir() / "ebba_auto_ops.ebba").string();
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(lib + ext);
  const std::string cli = EBBA_CLI;
  const std::string res = ebba::resourceRoot();
  ASSERT_EQ(sh(cli + " record --robot hexapod --track flat --library " + lib +
               " --operator op1 --schedule " + res + "/schedules/flat_operator.yaml > /dev/null"),
            0);
  ASSERT_EQ(sh(cli + " record --robot hexapod --track drc --library " + lib +
               " --operator op2 --schedule " + res + "/schedules/drc_operator.yaml > /dev/null"),
            0);
  const std::string report = (tmpDir() / "ebba_auto_run.json").string();
  ASSERT_EQ(sh(cli + " run --robot hexapod --track drc --mode cbr --library " + lib +
               " --seed 1 --max-time 300 --report " + report + " > /dev/null"),
            0);
  std::ifstream in(report);
  const auto j = nlohmann::json::parse(in);
  for (const char* k :
       {"accuracy", "efficiency", "stability", "failures", "completed", "overall"}) {
    EXPECT_TRUE(j["scores"].contains(k)) << k;
  }
  EXPECT_TRUE(j.contains("traversal_time_s"));
  EXPECT_TRUE(j.contains("new_context_evaluations"));
  EXPECT_TRUE(j.contains("experiences_recorded"));
  EXPECT_TRUE(j["scores"]["completed"].get<bool>());
  EXPECT_EQ(j["scores"]["failures"].get<int>(), 0);
  EXPECT_GT(j["scores"]["accuracy"].get<double>(), 50.0);
  EXPECT_GT(j["inferences"].get<int>(), 1);
  EXPECT_FALSE(j["score_trace"].empty());
  EXPECT_FALSE(j["behaviors"].empty());
}

// Learning (thesis 5.3.4): from a knowledge base of flat ground only, repeated autonomous runs
// with --learn over a step need fewer new context evaluations (Fig. 5.8).
TEST(Autonomous, LearningOverAnObstacleNeedsFewerNewContexts) {
  const std::string lib = (tmpDir() / "ebba_auto_learn.ebba").string();
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(lib + ext);
  const std::string cli = EBBA_CLI;
  ASSERT_EQ(sh(cli + " record --robot hexapod --track flat --library " + lib +
               " --operator op1 --schedule " + ebba::resourceRoot() +
               "/schedules/flat_operator.yaml > /dev/null"),
            0);
  const std::string track =
      std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/tracks/obstacle_step.yaml";
  std::vector<long long> contexts;
  std::vector<double> times;
  for (int run = 1; run <= 5; ++run) {
    const std::string report =
        (tmpDir() / ("ebba_learn_" + std::to_string(run) + ".json")).string();
    ASSERT_EQ(sh(cli + " run --robot hexapod --track " + track + " --mode cbr --library " + lib +
                 " --learn --max-velocity 0.1 --max-time 200 --seed " + std::to_string(run) +
                 " --report " + report + " > /dev/null"),
              0);
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in);
    EXPECT_TRUE(j["scores"]["completed"].get<bool>()) << run;
    EXPECT_GT(j["experiences_recorded"].get<long long>(), 0) << run;
    contexts.push_back(j["new_context_evaluations"].get<long long>());
    times.push_back(j["traversal_time_s"].get<double>());
  }
  // The first run meets the step's contexts for the first time; later runs know them.
  EXPECT_GT(contexts.front(), 0);
  EXPECT_LE(2 * contexts.back(), contexts.front());
  EXPECT_LE(contexts[3] + contexts[4], contexts[0] + contexts[1]);
  // Fig. 5.8's crossing time falls because the first session's flat-ground behaviors stumble
  // over the rails. Here the stability controller (3.3.3) carries even the flat-ground behaviors
  // over the 0.08 m step at the commanded pace (0.1 m/s here, the follower's top speed before
  // the hexapod's became the thesis' 0.15), so there is no time left to learn: every run,
  // the first included, must keep within 15 % of path length / commanded velocity (5 m at
  // 0.1 m/s), and learning must not cost pace.
  for (int run = 0; run < 5; ++run) EXPECT_LE(times[run], 1.15 * 50.0) << run + 1;
}

// Model-based mode (thesis 7.1): the quadruped follows a velocity step profile on flat ground
// with a SOGPR model trained from an automatically generated knowledge base.
TEST(Autonomous, ModelBasedQuadrupedFollowsAVelocityProfile) {
  const std::string lib = (tmpDir() / "ebba_auto_model.ebba").string();
  for (const char* ext : {"", "-wal", "-shm", ".generate-done", ".generate-lock"}) {
    fs::remove(lib + ext);
  }
  const std::string cli = EBBA_CLI;
  const std::string data = std::string(EBBA_TEST_DATA_DIR) + "/../../app/data";
  ASSERT_EQ(sh(cli + " kb generate --robot quadruped --grid " + data +
               "/quadruped_small_grid.yaml --scenarios " + ebba::resourceRoot() +
               "/generation/flat.yaml --library " + lib + " --jobs 2 > /dev/null 2>&1"),
            0);
  const std::string report = (tmpDir() / "ebba_model_run.json").string();
  ASSERT_EQ(sh(cli + " run --robot quadruped --track flat --mode model --library " + lib +
               " --profile " + ebba::resourceRoot() + "/profiles/velocity_steps.yaml --report " +
               report + " > /dev/null"),
            0);
  std::ifstream in(report);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scores"]["failures"].get<int>(), 0);
  const auto& p = j["profile"];
  ASSERT_EQ(p.size(), 5u);
  for (const auto& step : p) {
    EXPECT_NEAR(step["actual_vx"].get<double>(), step["commanded_vx"].get<double>(), 0.03)
        << step.dump();
  }
  // Up and down again: the fastest step is the fastest command.
  EXPECT_GT(p[2]["actual_vx"].get<double>(), p[0]["actual_vx"].get<double>() + 0.02);
  EXPECT_GT(p[2]["actual_vx"].get<double>(), p[4]["actual_vx"].get<double>() + 0.02);
  EXPECT_EQ(j["search_budget_s"].get<double>(), 1.0);  // thesis 7.1
  // Without the search's wall-clock limit (--budget-s 0) the run depends on the seed alone: two
  // runs side by side, each slowing the other, apply the same behaviors at the same times.
  const std::string a = (tmpDir() / "ebba_model_run_a.json").string();
  const std::string b = (tmpDir() / "ebba_model_run_b.json").string();
  const std::string run = cli + " run --robot quadruped --track flat --mode model --library " +
                          lib + " --profile " + ebba::resourceRoot() +
                          "/profiles/velocity_steps.yaml --budget-s 0 --report ";
  ASSERT_EQ(sh("(" + run + a + " > /dev/null & p=$!; " + run + b + " > /dev/null && wait $p)"), 0);
  std::ifstream fa(a), fb(b);
  const auto ja = nlohmann::json::parse(fa), jb = nlohmann::json::parse(fb);
  EXPECT_EQ(ja["search_budget_s"].get<double>(), 0.0);
  ASSERT_FALSE(ja["behaviors"].empty());
  EXPECT_EQ(ja["behaviors"], jb["behaviors"]);
  EXPECT_EQ(ja["scores"], jb["scores"]);
}

// The shipped demo knowledge over the DRC course's 0.1 m step (thesis 5.3): the case-based
// configurator, given the two scripted operators' knowledge (the shipped demo library), chooses
// other behaviors than the defaults, completes the step without a failure on every one of five
// seeds, as the empty library (the default tripod) does, and scores higher overall on every seed.
// At the speed the demo operators walked (their experiences reach 0.13 m/s, median 0.095), so
// the follower's top speed is pinned to 0.1 m/s. Measured (gcc Release, the hexapod's physics):
// the knowledge scores 81.0 / 83.0 / 81.4 / 83.0 / 82.1 % against 73.0 / 75.0 / 73.2 / 72.6 /
// 73.0 % (leads +8.0 .. +10.4); at the hexapod's 0.15 m/s, beyond what the demo knowledge holds,
// the leads shrink to +1.1 .. +4.0. The lead needs the same-gait merge (MergeRule::SameGait):
// eq. 5.7 over all gaits (`--merge all`) merged the flat operator's tripods with the climbing
// operator's gait 0.5 into phase_shift 0.17 (the centre of mass outside the support polygon) and
// scored below the empty library (median 59.6 against 61.3 % when measured).
TEST(Autonomous, CaseBasedOverAStepWithTheDemoKnowledgeCompletesIt) {
  const std::string cli = EBBA_CLI;
  const std::string demo = (tmpDir() / "ebba_auto_demo.ebba").string();
  const std::string empty = (tmpDir() / "ebba_auto_empty.ebba").string();
  for (const std::string& lib : {demo, empty}) {
    for (const char* ext : {"", "-wal", "-shm"}) fs::remove(lib + ext);
  }
  ASSERT_EQ(sh(cli + " kb create --robot hexapod --library " + demo + " > /dev/null"), 0);
  ASSERT_EQ(sh(cli + " kb import --library " + demo + " --csv " + ebba::resourceRoot() +
               "/libraries/demo_hexapod.csv > /dev/null"),
            0);
  ASSERT_EQ(sh(cli + " kb create --robot hexapod --library " + empty + " > /dev/null"), 0);
  const std::string track =
      std::string(EBBA_TEST_DATA_DIR) + "/../../app/data/tracks/drc_step.yaml";
  auto run = [&](const std::string& lib, int seed) {
    const std::string report =
        (tmpDir() / ("ebba_step_" + fs::path(lib).stem().string() + std::to_string(seed) + ".json"))
            .string();
    EXPECT_EQ(sh(cli + " run --robot hexapod --track " + track + " --mode cbr --library " + lib +
                 " --max-time 120 --max-velocity 0.1 --seed " + std::to_string(seed) +
                 " --report " + report + " > /dev/null"),
              0);
    std::ifstream in(report);
    return nlohmann::json::parse(in);
  };
  std::vector<double> stability_lead, overall_lead;
  for (int seed = 1; seed <= 5; ++seed) {
    const auto k = run(demo, seed), e = run(empty, seed);
    EXPECT_TRUE(k["scores"]["completed"].get<bool>()) << seed;
    EXPECT_EQ(k["scores"]["failures"].get<int>(), 0) << seed;
    stability_lead.push_back(k["scores"]["stability"].get<double>() -
                             e["scores"]["stability"].get<double>());
    overall_lead.push_back(k["scores"]["overall"].get<double>() -
                           e["scores"]["overall"].get<double>());
    // The knowledge changed the behavior: the empty library applies the defaults only.
    EXPECT_NE(k["behaviors"].dump(), e["behaviors"].dump()) << seed;
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  RecordProperty("median_stability_lead", std::to_string(median(stability_lead)));
  RecordProperty("median_overall_lead", std::to_string(median(overall_lead)));
  for (size_t i = 0; i < overall_lead.size(); ++i) {
    EXPECT_GT(overall_lead[i], 0.0) << "seed " << i + 1 << ": the knowledge does not pay";
  }
  EXPECT_GT(median(overall_lead), 3.0) << "the knowledge does not pay over the step";
}

// `ebba run --obstacle-clearance M` / `--no-obstacle-clearance` (the model-based configurator's
// foot lift over a step ahead): the report names what was in force (null: off, the thesis), and
// a value out of its range is exit 2 naming the option.
TEST(Autonomous, ObstacleClearanceIsAnOptionTheReportNames) {
  const std::string cli = EBBA_CLI;
  const std::string lib = (tmpDir() / "ebba_auto_clearance.ebba").string();
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(lib + ext);
  ASSERT_EQ(sh(cli + " kb create --robot hexapod --library " + lib + " > /dev/null"), 0);
  const std::string report = (tmpDir() / "ebba_auto_clearance.json").string();
  auto clearance = [&](const std::string& option) {
    fs::remove(report);
    EXPECT_EQ(sh(cli + " run --robot hexapod --track flat --mode cbr --max-time 1 --library " +
                 lib + " " + option + " --report " + report + " > /dev/null"),
              0)
        << option;
    std::ifstream in(report);
    return nlohmann::json::parse(in).at("obstacle_clearance_m");
  };
  EXPECT_EQ(clearance(""), 0.05);
  EXPECT_EQ(clearance("--obstacle-clearance 0.1"), 0.1);
  EXPECT_TRUE(clearance("--no-obstacle-clearance").is_null());
  const std::string out = (tmpDir() / "ebba_auto_clearance.txt").string();
  EXPECT_EQ(WEXITSTATUS(sh(cli + " run --robot hexapod --track flat --mode cbr --max-time 1 " +
                           "--library " + lib + " --obstacle-clearance 0.5 > " + out + " 2>&1")),
            2);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("--obstacle-clearance: 0.5 is out of range"), std::string::npos) << text;
}
