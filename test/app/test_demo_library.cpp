// The shipped demo knowledge base (resources/libraries/demo_hexapod.csv, the headless demo of
// ebba.sh): it must import into a hexapod library whole, hold both operators' knowledge bases,
// and let the case-based configurator drive.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli_run.h"
#include "core/resources.h"

namespace fs = std::filesystem;

TEST(DemoLibrary, ImportsWholeAndDrivesTheHexapod) {
  const fs::path dir = fs::temp_directory_path() / ("ebba_test_demo_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string lib = (dir / "demo.ebba").string();
  const std::string csv = ebba::resourceRoot() + "/libraries/demo_hexapod.csv";
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + lib).status, 0);
  const CliResult imp = runCli("kb import --library " + lib + " --csv " + csv);
  ASSERT_EQ(imp.status, 0) << imp.out;
  const CliResult stats = runCli("kb stats --library " + lib + " --json", false);
  ASSERT_EQ(stats.status, 0) << stats.out;
  const auto j = nlohmann::json::parse(stats.out);
  // Both operators' knowledge bases (SSM_Op1 on flat, SSM_Op2 on drc) and every row.
  EXPECT_EQ(j["robot"], "hexapod");
  std::set<std::string> ids;
  for (const auto& kb : j["knowledge_bases"]) ids.insert(kb["id"].get<std::string>());
  EXPECT_EQ(ids, (std::set<std::string>{"SSM_Op1", "SSM_Op2"}));
  ASSERT_EQ(j["totals"].size(), 1u);
  EXPECT_EQ(j["totals"][0]["experiences"].get<long long>(), 48);
  // A short autonomous stretch of the demo course from it: no failure, inferences made.
  const std::string report = (dir / "run.json").string();
  const CliResult run = runCli("run --robot hexapod --track drc --mode cbr --library " + lib +
                               " --max-time 20 --seed 1 --live 10 --report " + report);
  ASSERT_EQ(run.status, 0) << run.out;
  EXPECT_NE(run.out.find("t   10.0 s"), std::string::npos) << run.out;  // --live's line
  std::ifstream in(report);
  const auto r = nlohmann::json::parse(in);
  EXPECT_EQ(r["scores"]["failures"].get<int>(), 0);
  EXPECT_GT(r["inferences"].get<long long>(), 0);
  EXPECT_GT(r["scores"]["progress"].get<double>(), 0.0);
  fs::remove_all(dir);
}

// `ebba cbr rank` over the demo library, the expert-system view of 5.2: the ranking best s_c
// first and cut at --top, s_c = s_a s_z (eq. 5.2), the merged behavior of eq. 5.7 in both the JSON
// and the text form; a meta target given as a command and an unknown action are refused naming
// the feature or the library's actions.
TEST(DemoLibrary, CbrRankRanksMergesAndRefusesBadTargets) {
  const fs::path dir = fs::temp_directory_path() / ("ebba_test_rank_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string lib = (dir / "demo.ebba").string();
  ASSERT_EQ(runCli("kb create --robot hexapod --library " + lib).status, 0);
  ASSERT_EQ(runCli("kb import --library " + lib + " --csv " + ebba::resourceRoot() +
                   "/libraries/demo_hexapod.csv")
                .status,
            0);
  const std::string query = "cbr rank --library " + lib +
                            " --target velocity_x=0.1,velocity_rot=0 --context slope_x=10 --k 3";
  const CliResult r = runCli(query + " --top 4 --json", false);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robot"], "hexapod");
  EXPECT_EQ(j["action"], "walk");
  EXPECT_DOUBLE_EQ(j["target"]["velocity_x"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["context"]["slope_x"].get<double>(), 10.0);
  // The demo library has no context exponent of its own: eq. 5.2's s_c = s_a s_z.
  EXPECT_DOUBLE_EQ(j["context_exponent"].get<double>(), 1.0);
  const auto& ranking = j["ranking"];
  ASSERT_EQ(ranking.size(), 4u);
  for (size_t i = 0; i < ranking.size(); ++i) {
    const double sc = ranking[i]["s_c"].get<double>();
    EXPECT_NEAR(sc, ranking[i]["s_a"].get<double>() * ranking[i]["s_z"].get<double>(), 1e-12);
    if (i > 0) {
      EXPECT_LE(sc, ranking[i - 1]["s_c"].get<double>());
    }
    EXPECT_EQ(ranking[i]["rank"].get<int>(), static_cast<int>(i + 1));
  }
  EXPECT_EQ(j["inference"]["k"].get<int>(), 3);
  EXPECT_FALSE(j["inference"]["is_default"].get<bool>());
  EXPECT_EQ(j["inference"]["behavior"].size(), 19u);
  // The text form shows the same ranking and the merged behavior.
  const CliResult text = runCli(query + " --top 4", false);
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("#4 "), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("#5 "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("merged behavior (eq. 5.7, K = 3, context exponent 1)"),
            std::string::npos)
      << text.out;
  // A library that stores an exponent (`kb set`, or `kb standard` from its recipe) ranks with
  // it, and --context-exponent overrides it; bad values are refused, `none` clears it.
  EXPECT_EQ(runCli("kb set --library " + lib + " --context-exponent 0.5").status, 2);
  EXPECT_EQ(runCli("kb set --library " + lib + " --context-exponent sharp").status, 2);
  ASSERT_EQ(runCli("kb set --library " + lib + " --context-exponent 20").status, 0);
  const CliResult sharp = runCli(query + " --top 4 --json", false);
  ASSERT_EQ(sharp.status, 0) << sharp.out;
  const auto js = nlohmann::json::parse(sharp.out);
  EXPECT_DOUBLE_EQ(js["context_exponent"].get<double>(), 20.0);
  for (const auto& c : js["ranking"]) {
    EXPECT_NEAR(c["s_c"].get<double>(),
                c["s_a"].get<double>() * std::pow(c["s_z"].get<double>(), 20.0), 1e-12);
  }
  const CliResult eq52 = runCli(query + " --top 4 --json --context-exponent 1", false);
  ASSERT_EQ(eq52.status, 0) << eq52.out;
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(eq52.out)["context_exponent"].get<double>(), 1.0);
  EXPECT_EQ(nlohmann::json::parse(eq52.out)["ranking"], j["ranking"]);
  ASSERT_EQ(runCli("kb set --library " + lib + " --context-exponent none").status, 0);
  const CliResult cleared = runCli(query + " --top 4 --json", false);
  EXPECT_EQ(nlohmann::json::parse(cleared.out)["ranking"], j["ranking"]);
  // A meta target cannot be commanded; an unknown action names the library's actions.
  const CliResult meta = runCli("cbr rank --library " + lib + " --target ssm=0.2");
  EXPECT_EQ(meta.status, 2);
  EXPECT_NE(meta.out.find("ssm is a meta target"), std::string::npos) << meta.out;
  const CliResult action = runCli("cbr rank --library " + lib + " --action swim");
  EXPECT_EQ(action.status, 2);
  EXPECT_NE(action.out.find("walk"), std::string::npos) << action.out;
  fs::remove_all(dir);
}
