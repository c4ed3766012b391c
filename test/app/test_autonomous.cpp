// The autonomous mode (thesis 5.3): a knowledge base recorded by scripted operators lets the
// case-based configurator drive the hexapod over the DRC track; the run is scored (5.3.1).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/resources.h"

namespace fs = std::filesystem;

namespace {

int sh(const std::string& cmd) {
  return std::system(cmd.c_str());
}

}  // namespace

TEST(Autonomous, CaseBasedRunOverDrcFromOperatorKnowledge) {
  const std::string lib = (fs::temp_directory_path() / "ebba_auto_ops.ebba").string();
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(lib + ext);
  const std::string cli = EBBA_CLI;
  const std::string res = ebba::resourceRoot();
  ASSERT_EQ(sh(cli + " record --robot hexapod --track flat --library " + lib +
               " --operator op1 --schedule " + res + "/schedules/flat_operator.yaml > /dev/null"),
            0);
  ASSERT_EQ(sh(cli + " record --robot hexapod --track drc --library " + lib +
               " --operator op2 --schedule " + res + "/schedules/drc_operator.yaml > /dev/null"),
            0);
  const std::string report = (fs::temp_directory_path() / "ebba_auto_run.json").string();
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
