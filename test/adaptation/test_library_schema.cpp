// Library schema versions: a library written by the previous schema (version 1, before the run
// history) opens, keeps every experience, gains the runs table and is version 2 afterwards.
#include <gtest/gtest.h>

#include <filesystem>

#include "adaptation/knowledge_base.h"
#include "adaptation/library_schema.h"
#include "core/input_error.h"

using namespace ebba;
using namespace ebba::adaptation;
namespace fs = std::filesystem;

namespace {

// A copy of the committed version-1 file (6 experiences of one behavior, operator v1_operator).
std::string copyOfV1(const std::string& tag) {
  const fs::path to = fs::temp_directory_path() / ("ebba_schema_" + tag + ".ebba");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(to.string() + ext);
  fs::copy_file(std::string(EBBA_TEST_DATA_DIR) + "/library_v1.ebba", to);
  return to.string();
}

}  // namespace

TEST(LibrarySchema, MigrationsChainFromVersionOneToTheCurrent) {
  const auto& steps = schemaMigrations();
  ASSERT_EQ(static_cast<int>(steps.size()), kLibrarySchemaVersion - 1);
  for (size_t i = 0; i < steps.size(); ++i) EXPECT_EQ(steps[i].from, static_cast<int>(i) + 1);
  EXPECT_EQ(BehaviorLibrary::kSchemaVersion, kLibrarySchemaVersion);
}

TEST(LibrarySchema, AVersionOneLibraryOpensAndIsMigrated) {
  const std::string path = copyOfV1("open");
  ExperienceFilter all;
  all.setup = "sim";
  {
    BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
    EXPECT_EQ(lib.metaValue("schema_version"), std::to_string(kLibrarySchemaVersion));
    EXPECT_EQ(lib.experienceCount(all), 6);
    const auto es = lib.experiences(all);
    ASSERT_EQ(es.size(), 6u);
    EXPECT_EQ(es[0].operator_name, "v1_operator");
    EXPECT_TRUE(lib.runs().empty());
    // The new table works in the migrated file.
    RunEntry r;
    r.robot = "hexapod";
    r.track = "flat";
    r.mode = "manual";
    r.operator_name = "v1_operator";
    r.accuracy = 90.0;
    r.completed = true;
    r.overall = 80.0;
    EXPECT_GT(lib.storeRun(r), 0);
    EXPECT_EQ(lib.integrityCheck(), "ok");
  }
  // Opening again finds version 2 and migrates nothing twice.
  BehaviorLibrary again = BehaviorLibrary::open(path, "hexapod");
  EXPECT_EQ(again.experienceCount(all), 6);
  ASSERT_EQ(again.runs().size(), 1u);
  EXPECT_EQ(again.runs()[0].operator_name, "v1_operator");
}

TEST(LibrarySchema, RunsRoundTripAndBadRunsAreRefused) {
  const fs::path path = fs::temp_directory_path() / "ebba_schema_runs.ebba";
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path.string() + ext);
  BehaviorLibrary lib = BehaviorLibrary::create(
      path.string(), LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod")));
  RunEntry r;
  r.started = "2026-12-16T10:00:00Z";
  r.robot = "hexapod";
  r.track = "drc";
  r.operator_name = "alice";
  r.mode = "cbr";
  r.duration_s = 212.5;
  r.accuracy = 93.5;
  r.efficiency = 41.0;
  r.stability = 30.25;
  r.failures = 1;
  r.completed = true;
  r.progress = 1.0;
  r.overall = 66.2;
  r.settings = R"({"seed":1})";
  lib.storeRun(r);
  const auto runs = lib.runs();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].started, r.started);
  EXPECT_EQ(runs[0].track, "drc");
  EXPECT_EQ(runs[0].mode, "cbr");
  EXPECT_DOUBLE_EQ(runs[0].duration_s, 212.5);
  EXPECT_DOUBLE_EQ(runs[0].stability, 30.25);
  EXPECT_EQ(runs[0].failures, 1);
  EXPECT_TRUE(runs[0].completed);
  EXPECT_EQ(runs[0].settings, r.settings);
  RunEntry bad = r;
  bad.overall = std::nan("");
  EXPECT_THROW(lib.storeRun(bad), InputError);
  bad = r;
  bad.track.clear();
  EXPECT_THROW(lib.storeRun(bad), InputError);
  EXPECT_EQ(lib.runs().size(), 1u);
}
