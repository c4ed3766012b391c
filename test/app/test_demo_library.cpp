// The shipped demo knowledge base (resources/libraries/demo_hexapod.csv, the headless demo of
// ebba.sh): it must import into a hexapod library whole, hold both operators' knowledge bases,
// and let the case-based configurator drive.
#include <gtest/gtest.h>
#include <unistd.h>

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
  EXPECT_EQ(j["totals"][0]["experiences"].get<long long>(), 59);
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
