// The run history as a user reads it: `ebba run` stores its run (also one the time limit cut
// short) with its score trace, and `ebba kb stats --runs --compare A,B` sets two runs side by
// side along the path; bad ids are refused with exit status 2 and a message naming them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "adaptation/knowledge_base.h"
#include "cli_run.h"

namespace fs = std::filesystem;

namespace {

std::string freshLibrary() {
  const fs::path p =
      fs::temp_directory_path() / ("ebba_run_history_" + std::to_string(::getpid()) + ".ebba");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(p.string() + ext);
  const CliResult r = runCli("kb create --robot hexapod --library " + p.string());
  EXPECT_EQ(r.status, 0) << r.out;
  return p.string();
}

}  // namespace

TEST(RunHistoryCli, RunsCutShortAreStoredWithTracesAndCompareAlongThePath) {
  const std::string lib = freshLibrary();
  for (const char* who : {"ann", "ben"}) {
    const CliResult r =
        runCli("run --robot hexapod --track flat --library " + lib + " --max-time 12 --operator " +
               who + (std::string(who) == "ben" ? " --max-velocity 0.06" : ""));
    ASSERT_EQ(r.status, 0) << r.out;
  }
  const auto runs = ebba::adaptation::BehaviorLibrary::open(lib, "hexapod").runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].operator_name, "ann");
  EXPECT_FALSE(runs[0].completed);
  EXPECT_NEAR(runs[0].duration_s, 12.0, 0.05);

  const CliResult text = runCli("kb stats --library " + lib + " --runs --compare 1,2 --every 0.5");
  ASSERT_EQ(text.status, 0) << text.out;
  EXPECT_NE(text.out.find("A: run 1"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("B: run 2"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("B leads by"), std::string::npos) << text.out;

  const CliResult js = runCli(
      "kb stats --library " + lib + " --runs --compare 1,2 --json --score efficiency", false);
  ASSERT_EQ(js.status, 0) << js.out;
  const nlohmann::json j = nlohmann::json::parse(js.out);
  EXPECT_EQ(j["score"], "efficiency");
  ASSERT_GE(j["rows"].size(), 2u);
  // Ben walked slower: along the same stretch of path he took longer.
  const nlohmann::json& last = j["rows"].back();
  EXPECT_DOUBLE_EQ(last["s_m"].get<double>(),
                   j["common_m"].get<double>() + j["rows"][0]["s_m"].get<double>());
  EXPECT_GT(last["b"]["t_s"].get<double>(), last["a"]["t_s"].get<double>());
  EXPECT_NEAR(last["lead"].get<double>(),
              last["b"]["efficiency"].get<double>() - last["a"]["efficiency"].get<double>(), 1e-9);

  for (const std::string bad : {"1,9", "1", "0,1", "1.5,2"}) {
    const CliResult r = runCli("kb stats --library " + lib + " --runs --compare " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("compare"), std::string::npos) << bad << ": " << r.out;
  }
}
