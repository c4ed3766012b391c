// The experiments that learn or record on the way, at a toy size through the CLI: cbr-vs-model
// (training chains into copies of the library), learning (sessions each from the previous one's
// library) and operators (recordings, merges, autonomous runs): their runs, the libraries they
// leave, the report's formats, and a second run that finds everything stored.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "adaptation/knowledge_base.h"
#include "cli_run.h"
#include "experiment_test_util.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace ebba::app {
namespace {

using experiment_test::lines;
using experiment_test::readJson;
using experiment_test::readText;

std::int64_t experiencesIn(const std::string& lib) {
  adaptation::ExperienceFilter all;
  all.all_setups = true;
  return adaptation::BehaviorLibrary::open(lib).experienceCount(all);
}

void expectFiles(const fs::path& out, const std::string& name, bool holds) {
  const std::string md = readText(out / (name + ".md"));
  EXPECT_EQ(md.rfind("# " + name + ":", 0), 0u) << md;
  EXPECT_NE(md.find(holds ? "holds**" : "does not hold**"), std::string::npos) << md;
  EXPECT_EQ(readText(out / (name + ".png")).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const auto csv = lines(readText(out / (name + ".csv")));
  const size_t columns = std::count(csv.at(0).begin(), csv.at(0).end(), ',');
  for (const auto& l : csv) EXPECT_EQ(std::count(l.begin(), l.end(), ','), columns) << l;
}

TEST(ExperimentCli, CbrVsModelTrainsEachConfiguratorOnItsOwnCopyOfTheLibrary) {
  const fs::path dir = experiment_test::scratch("cvm");
  const std::string lib = experiment_test::recordLibrary(dir);
  const std::int64_t before = experiencesIn(lib);
  const std::string cmd = "experiment run cbr-vs-model --robot hexapod --library " + lib +
                          " --seeds 1 --max-time 8 --jobs 2 --out " + (dir / "out").string();
  const CliResult r = runCli(cmd, false);
  ASSERT_EQ(r.status, 0) << r.out;
  const json j = readJson(dir / "out" / "cbr-vs-model.json");
  EXPECT_EQ(j.at("training_runs"), 5);
  ASSERT_EQ(j.at("runs").size(), 16u);  // 2 x 5 training runs, 2 x 3 conditions x 1 seed
  std::set<std::string> trainedFrom;
  for (const json& run : j.at("runs")) {
    const json& in = run.at("input");
    ASSERT_FALSE(run.at("result").contains("error")) << run.dump();
    EXPECT_FALSE(run.at("result").at("steps").empty());
    for (const json& s : run.at("result").at("steps")) {
      EXPECT_GE(s.at("position_error_m").get<double>(), 0.0);
      EXPECT_TRUE(s.at("behavior").contains("phase_shift"));
    }
    if (run.at("phase") == "training") {
      // Each training run starts from its predecessor's library and leaves its own.
      const int after = in.at("after_training_runs").get<int>();
      const std::string mode = in.at("mode");
      EXPECT_EQ(in.at("library").get<std::string>(),
                after == 0 ? lib
                           : (dir / "out" / "cbr-vs-model.libs" /
                              (mode + "-train-" + std::to_string(after) + ".ebba"))
                                 .string());
      const std::string out = in.at("library_out");
      ASSERT_TRUE(fs::exists(out)) << out;
      EXPECT_GE(experiencesIn(out), experiencesIn(in.at("library")));
      trainedFrom.insert(in.at("library").get<std::string>());
    }
  }
  EXPECT_EQ(trainedFrom.size(), 9u);      // the given library and 4 of each chain
  EXPECT_EQ(experiencesIn(lib), before);  // the given library is never written
  expectFiles(dir / "out", "cbr-vs-model", j.at("finding_holds").get<bool>());
  EXPECT_EQ(lines(readText(dir / "out" / "cbr-vs-model.csv")).size(), 17u);

  const CliResult again = runCli(cmd, false);
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("16 found done"), std::string::npos) << again.out;
  EXPECT_EQ(readJson(dir / "out" / "cbr-vs-model.json").at("runs").dump(), j.at("runs").dump());
  fs::remove_all(dir);
}

TEST(ExperimentCli, LearningChainsTwelveSessionsThroughTheirLibraries) {
  const fs::path dir = experiment_test::scratch("learning");
  const std::string lib = experiment_test::recordLibrary(dir);
  const CliResult r = runCli("experiment run learning --library " + lib + " --track " +
                                 experiment_test::stepTrack() + " --seeds 1 --max-time 6 --out " +
                                 (dir / "out").string(),
                             false);
  ASSERT_EQ(r.status, 0) << r.out;
  const json j = readJson(dir / "out" / "learning.json");
  ASSERT_EQ(j.at("runs").size(), 12u);
  std::string previous = lib;
  std::int64_t count = experiencesIn(lib);
  for (const json& run : j.at("runs")) {
    const json& in = run.at("input");
    EXPECT_EQ(in.at("library").get<std::string>(), previous);
    previous = in.at("library_out").get<std::string>();
    ASSERT_TRUE(fs::exists(previous));
    const std::int64_t now = experiencesIn(previous);
    // Every session keeps what it learned: its library holds its predecessor's and its own.
    EXPECT_EQ(now, count + run.at("result").at("experiences_recorded").get<std::int64_t>());
    count = now;
  }
  expectFiles(dir / "out", "learning", j.at("finding_holds").get<bool>());
  EXPECT_EQ(lines(readText(dir / "out" / "learning.csv")).size(), 13u);
  fs::remove_all(dir);
}

TEST(ExperimentCli, OperatorsRecordMergeAndRunEveryKnowledgeBase) {
  const fs::path dir = experiment_test::scratch("operators");
  const fs::path out = dir / "out";
  const CliResult r = runCli(
      "experiment run operators --seeds 1 --max-time 6 --jobs 2 --out " + out.string(), false);
  ASSERT_EQ(r.status, 0) << r.out;
  const json j = readJson(out / "operators.json");
  ASSERT_EQ(j.at("recordings").size(), 10u);  // 5 styles on indoor and outdoor
  ASSERT_EQ(j.at("runs").size(), 8u);         // OutOp1-5, Out, In, Full at one seed
  std::int64_t outdoor = 0, all = 0;
  for (const json& rec : j.at("recordings")) {
    const std::string lib = rec.at("input").at("library_out");
    ASSERT_TRUE(fs::exists(lib)) << lib;
    EXPECT_EQ(experiencesIn(lib), rec.at("result").at("stored").get<std::int64_t>());
    all += experiencesIn(lib);
    if (rec.at("input").at("track") == "outdoor") outdoor += experiencesIn(lib);
  }
  // The merged bases hold exactly their sources' experiences.
  EXPECT_EQ(experiencesIn((out / "operators.libs" / "kb-Out.ebba").string()), outdoor);
  EXPECT_EQ(experiencesIn((out / "operators.libs" / "kb-Full.ebba").string()), all);
  std::set<std::string> kbs;
  for (const json& run : j.at("runs")) kbs.insert(run.at("knowledge_base").get<std::string>());
  EXPECT_EQ(kbs.size(), 8u);
  EXPECT_TRUE(kbs.count("Full"));
  expectFiles(out, "operators", j.at("finding_holds").get<bool>());
  const CliResult again = runCli(
      "experiment run operators --seeds 1 --max-time 6 --jobs 2 --out " + out.string(), false);
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("18 found done"), std::string::npos) << again.out;
  EXPECT_EQ(readJson(out / "operators.json").at("runs").dump(), j.at("runs").dump());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ebba::app
