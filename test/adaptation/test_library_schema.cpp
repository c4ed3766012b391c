// Library schema versions: libraries written by earlier schemas (version 1, before the run
// history; version 2, before the runs' score traces) open, keep every experience and run, and
// are at the current version afterwards.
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

// A copy of the committed version-2 file (library_v1.ebba opened by the version-2 program, then
// one completed case-based run on flat by v1_operator, overall 87.7 %).
std::string copyOfV2(const std::string& tag) {
  const fs::path to = fs::temp_directory_path() / ("ebba_schema_v2_" + tag + ".ebba");
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(to.string() + ext);
  fs::copy_file(std::string(EBBA_TEST_DATA_DIR) + "/library_v2.ebba", to);
  return to.string();
}

RunTracePoint tracePoint(double s, double t, double overall, int failures = 0) {
  RunTracePoint p;
  p.s_m = s;
  p.t_s = t;
  p.accuracy = 90.0;
  p.efficiency = 50.0;
  p.stability = 80.0;
  p.overall = overall;
  p.failures = failures;
  return p;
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

TEST(LibrarySchema, AVersionTwoLibraryKeepsItsRunsAndGainsTheTraceTable) {
  const std::string path = copyOfV2("open");
  ExperienceFilter all;
  all.setup = "sim";
  std::int64_t id = 0;
  {
    BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
    EXPECT_EQ(lib.metaValue("schema_version"), std::to_string(kLibrarySchemaVersion));
    EXPECT_EQ(lib.experienceCount(all), 6);
    const auto runs = lib.runs();
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].operator_name, "v1_operator");
    EXPECT_EQ(runs[0].track, "flat");
    EXPECT_TRUE(runs[0].completed);
    EXPECT_NEAR(runs[0].overall, 87.7, 0.05);
    // The run of version 2 has no trace; a new one keeps its trace.
    EXPECT_TRUE(lib.runTrace(runs[0].id).empty());
    RunEntry r = runs[0];
    r.trace = {tracePoint(0.0, 0.0, 25.0), tracePoint(0.5, 5.0, 70.0),
               tracePoint(1.0, 10.0, 72.5, 1)};
    id = lib.storeRun(r);
    EXPECT_EQ(lib.integrityCheck(), "ok");
  }
  BehaviorLibrary again = BehaviorLibrary::open(path, "hexapod");
  ASSERT_EQ(again.runs().size(), 2u);
  EXPECT_TRUE(again.runs()[1].trace.empty());  // runs() leaves the traces in the file
  const auto trace = again.runTrace(id);
  ASSERT_EQ(trace.size(), 3u);
  EXPECT_EQ(trace[2], tracePoint(1.0, 10.0, 72.5, 1));
  EXPECT_EQ(trace[1], tracePoint(0.5, 5.0, 70.0));
}

TEST(LibrarySchema, ABadTraceIsRefusedWithTheRunAndTheRunIsNotStored) {
  const fs::path path = fs::temp_directory_path() / "ebba_schema_trace.ebba";
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path.string() + ext);
  BehaviorLibrary lib = BehaviorLibrary::create(
      path.string(), LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod")));
  RunEntry r;
  r.robot = "hexapod";
  r.track = "drc";
  r.mode = "manual";
  r.trace = {tracePoint(0.0, 0.0, 25.0), tracePoint(0.5, 5.0, 70.0)};
  const std::int64_t good = lib.storeRun(r);
  const auto expectRefused = [&](const RunEntry& bad, const std::string& what) {
    try {
      lib.storeRun(bad);
      ADD_FAILURE() << "stored a run with " << what;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  };
  RunEntry bad = r;
  bad.trace[1].overall = std::nan("");
  expectRefused(bad, "trace point 2: overall is not finite");
  bad = r;
  bad.trace[1].s_m = -1.0;
  expectRefused(bad, "trace point 2: s_m goes backwards");
  bad = r;
  bad.trace[0].failures = -1;
  expectRefused(bad, "trace point 1: failures is negative");
  // Nothing of the refused runs is in the file: one run, two trace rows.
  ASSERT_EQ(lib.runs().size(), 1u);
  EXPECT_EQ(lib.runTrace(good).size(), 2u);
  EXPECT_THROW(lib.runTrace(good + 7), InputError);
}
