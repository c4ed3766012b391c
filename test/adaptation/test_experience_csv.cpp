// CSV export/import of experiences: byte-identical round trip, header with units, all-or-nothing
// import with the line of a malformed row; and crash safety of the library file (a writer killed
// with SIGKILL mid-stream loses nothing whose store() returned).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "adaptation/experience_csv.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/round_trip.h"
#include "core/input_error.h"
#include "kb_test_util.h"

namespace ebba::adaptation {
namespace {

using control::Param;
using test::sampleExperience;
using test::TempDir;

const LibraryConfig& hexapodConfig() {
  static const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  return c;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

ExperienceFilter allSetups() {
  ExperienceFilter f;
  f.all_setups = true;
  return f;
}

// Experiences with awkward values: non-terminating binary fractions, tiny and huge magnitudes,
// NaN features, names that need quoting.
void fillAwkward(BehaviorLibrary* lib) {
  control::Behavior b = hexapodConfig().behavior.defaults();
  for (int i = 0; i < 6; ++i) {
    b[Param::t_cycle] = 2.0 + i / 3.0;
    b[Param::step_length_x] = 0.08 * i - 0.2;  // within the limits [-0.25, 0.25]
    Experience e = sampleExperience(i, b);
    e.z[0] = std::sqrt(2.0) * i;
    e.p[int(PerformanceFeature::power)] = 1e-300 + i;
    e.p[int(PerformanceFeature::epd)] = i == 2 ? std::nan("") : 1.0 / 7.0 * i;
    e.p[int(PerformanceFeature::velocity_x)] = -1.5e-7 * i;
    e.operator_name = i % 2 ? "Smith, J." : "op \"one\"";
    e.setup = i < 4 ? "sim" : "real";
    e.selection = i % 3 ? Selection::Manual : Selection::Auto;
    e.wall_time = "2024-05-01T12:00:0" + std::to_string(i) + ".125Z";
    e.sim_time = 0.1 * i;
    e.cycle_duration = 2.0 + i / 3.0;
    lib->store(e);
  }
}

TEST(ExperienceCsv, HeaderNamesFeaturesWithUnits) {
  const auto& h = experienceCsvHeader();
  ASSERT_EQ(h.size(), 12u + 19 + 4 + 10);
  EXPECT_EQ(h[0], "robot");
  EXPECT_EQ(h[11], "cycle_duration [s]");
  EXPECT_EQ(h[12], "body_rot_roll [rad]");
  EXPECT_EQ(h[12 + 6], "com_cpg_scale");  // dimensionless
  EXPECT_EQ(h[12 + 14], "t_cycle [s]");
  EXPECT_EQ(h[31], "slope_x [deg]");
  EXPECT_EQ(h[34], "roughness [%]");
  EXPECT_EQ(h[35], "velocity_x [m/s]");
  EXPECT_EQ(h[44], "vibration [rad^2/s^2]");
}

TEST(ExperienceCsv, ExportImportExportIsByteIdentical) {
  TempDir dir;
  BehaviorLibrary a = BehaviorLibrary::create(dir.file("a.ebba"), hexapodConfig());
  fillAwkward(&a);
  EXPECT_EQ(exportExperienceCsv(a, allSetups(), dir.file("a.csv")), 6);
  BehaviorLibrary b = BehaviorLibrary::create(dir.file("b.ebba"), hexapodConfig());
  EXPECT_EQ(importExperienceCsv(b, dir.file("a.csv")), 6);
  EXPECT_EQ(exportExperienceCsv(b, allSetups(), dir.file("b.csv")), 6);
  const std::string first = readAll(dir.file("a.csv")), second = readAll(dir.file("b.csv"));
  EXPECT_EQ(first, second);
  EXPECT_NE(first.find("\"Smith, J.\""), std::string::npos);
  EXPECT_NE(first.find("\"op \"\"one\"\"\""), std::string::npos);
  EXPECT_NE(first.find(",nan,"), std::string::npos);
  // Values survive bit for bit, and the imported file's statistics equal the original's.
  const auto ea = a.experiences(allSetups()), eb = b.experiences(allSetups());
  ASSERT_EQ(ea.size(), eb.size());
  for (size_t i = 0; i < ea.size(); ++i) {
    EXPECT_EQ(ea[i].b, eb[i].b);
    EXPECT_EQ(ea[i].z, eb[i].z);
    EXPECT_EQ(ea[i].p[int(PerformanceFeature::power)], eb[i].p[int(PerformanceFeature::power)]);
    EXPECT_EQ(ea[i].operator_name, eb[i].operator_name);
  }
  ExperienceFilter sim;
  sim.setup = "sim";
  EXPECT_EQ(a.stats(sim).hours, b.stats(sim).hours);
  EXPECT_EQ(a.stats(sim).behaviors, b.stats(sim).behaviors);
}

// Writes a CSV of three good rows with row `bad_line` (1-based file line) replaced by `bad`.
std::string csvWithBadRow(const TempDir& dir, int bad_line, const std::string& bad) {
  BehaviorLibrary a = BehaviorLibrary::create(dir.file("src.ebba"), hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  for (int i = 0; i < 4; ++i) a.store(sampleExperience(i, def));
  std::ostringstream csv;
  writeExperienceCsv(csv, a.experiences(allSetups()));
  std::istringstream in(csv.str());
  std::string line, out;
  for (int n = 1; std::getline(in, line); ++n) out += (n == bad_line ? bad : line) + "\n";
  const std::string path = dir.file("bad.csv");
  std::ofstream(path, std::ios::binary) << out;
  return path;
}

TEST(ExperienceCsv, MalformedRowNamesItsLineAndImportsNothing) {
  struct Case {
    std::string bad, expected;
  };
  const std::string good =
      "hexapod,sim,walk,cpg,manual,op1,op1,s1,indoor,2024-05-01T12:00:00.000Z,2,2";
  // The 19 behavior values (the defaults: an import checks the limits), then 14 features.
  std::vector<std::string> values;
  const control::Behavior def = hexapodConfig().behavior.defaults();
  for (int i = 0; i < 19; ++i) values.push_back(roundTrip(def[i]));
  for (int i = 0; i < 4 + 10; ++i) values.push_back("0.5");
  auto tailFrom = [&](size_t first) {
    std::string t;
    for (size_t i = first; i < values.size(); ++i) t += "," + values[i];
    return t;
  };
  const std::string tail = tailFrom(0);
  const std::vector<Case> cases = {
      {good + tail, ""},                                                  // control
      {good + ",0.5,abc" + tailFrom(2), "'abc' is not a finite number"},  // bad number
      {good + tailFrom(1), "expected 45 fields, found 44"},               // short row
      {"hexapod,moon" + good.substr(11) + tail, "unknown setup 'moon'"},  // validation
      {"hexapod,sim,walk,cpg,sometimes" + good.substr(26) + tail, "selection must be"},
      {good + tail + ",\"open", "unterminated quoted field"},
  };
  for (const auto& c : cases) {
    TempDir dir;
    const std::string path = csvWithBadRow(dir, 4, c.bad);
    BehaviorLibrary lib = BehaviorLibrary::create(dir.file("dst.ebba"), hexapodConfig());
    if (c.expected.empty()) {
      EXPECT_EQ(importExperienceCsv(lib, path), 4);
      continue;
    }
    try {
      importExperienceCsv(lib, path);
      ADD_FAILURE() << "imported: " << c.bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.line(), 4) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.csv:4:"), std::string::npos) << e.what();
    }
    EXPECT_EQ(lib.experienceCount(allSetups()), 0) << c.expected;  // all or nothing
  }
}

TEST(ExperienceCsv, WrongHeaderIsAnErrorOnLineOne) {
  TempDir dir;
  const std::string path = csvWithBadRow(dir, 1, "robot,setup");
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("dst.ebba"), hexapodConfig());
  try {
    importExperienceCsv(lib, path);
    ADD_FAILURE() << "imported";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("missing column 'action'"), std::string::npos) << e.what();
  }
}

// A recorder killed mid-stream (SIGKILL, no chance to clean up): the file opens clean and holds
// every experience whose store() had returned, as reported by the child through a pipe.
TEST(BehaviorLibraryCrash, SigkillMidStreamLosesNothingStored) {
  TempDir dir;
  const std::string path = dir.file("crash.ebba");
  { BehaviorLibrary::create(path, hexapodConfig()); }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    try {
      BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
      control::Behavior b = hexapodConfig().behavior.defaults();
      for (int i = 0;; ++i) {
        b[Param::t_cycle] = 1.0 + (i % 500) * 0.01;  // new and repeated behaviors
        const std::int64_t id = lib.store(sampleExperience(i, b));
        if (write(fds[1], &id, sizeof(id)) != sizeof(id)) _exit(3);
      }
    } catch (...) {
      _exit(2);
    }
  }
  close(fds[1]);
  std::vector<std::int64_t> reported;
  std::int64_t id = 0;
  while (reported.size() < 60 && read(fds[0], &id, sizeof(id)) == sizeof(id)) {
    reported.push_back(id);
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited early with status " << WEXITSTATUS(status);
  while (read(fds[0], &id, sizeof(id)) == sizeof(id)) reported.push_back(id);
  close(fds[0]);
  ASSERT_GE(reported.size(), 60u);

  BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
  EXPECT_EQ(lib.integrityCheck(), "ok");
  const auto stored = lib.experiences(allSetups());
  std::set<std::int64_t> ids;
  for (const auto& e : stored) ids.insert(e.id);
  for (std::int64_t r : reported) EXPECT_TRUE(ids.count(r)) << "lost experience " << r;
  // At most the one being written when the signal came may be there unreported.
  EXPECT_LE(stored.size(), reported.size() + 1);
  // And the file still takes new experiences.
  EXPECT_GT(lib.store(sampleExperience(0, hexapodConfig().behavior.defaults())), 0);
}

}  // namespace
}  // namespace ebba::adaptation
