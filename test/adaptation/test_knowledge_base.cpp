// BehaviorLibrary: create/open, store and query, setups that never mix, Table 4.1 statistics on a
// hand-checked knowledge base, merges that add up, and open errors.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "adaptation/case_base.h"
#include "adaptation/knowledge_base.h"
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

ExperienceFilter setupFilter(const std::string& setup) {
  ExperienceFilter f;
  f.setup = setup;
  return f;
}

void expectSameExperience(const Experience& a, const Experience& b) {
  EXPECT_EQ(a.b, b.b);
  for (int i = 0; i < kContextSize; ++i) EXPECT_EQ(a.z[i], b.z[i]) << i;
  for (int i = 0; i < kPerformanceSize; ++i) {
    if (std::isnan(a.p[i])) {
      EXPECT_TRUE(std::isnan(b.p[i])) << i;
    } else {
      EXPECT_EQ(a.p[i], b.p[i]) << i;
    }
  }
  EXPECT_EQ(a.setup, b.setup);
  EXPECT_EQ(a.action, b.action);
  EXPECT_EQ(a.motion_controller, b.motion_controller);
  EXPECT_EQ(a.selection, b.selection);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.operator_name, b.operator_name);
  EXPECT_EQ(a.session, b.session);
  EXPECT_EQ(a.track, b.track);
  EXPECT_EQ(a.wall_time, b.wall_time);
  EXPECT_EQ(a.sim_time, b.sim_time);
  EXPECT_EQ(a.cycle_duration, b.cycle_duration);
}

TEST(BehaviorLibrary, CreateThenOpenIsSelfContained) {
  TempDir dir;
  const std::string path = dir.file("hexapod.ebba");
  { BehaviorLibrary::create(path, hexapodConfig()); }
  EXPECT_THROW(BehaviorLibrary::create(path, hexapodConfig()), InputError);  // exists
  const BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
  EXPECT_EQ(lib.robot(), "hexapod");
  EXPECT_EQ(lib.config().toYaml(), hexapodConfig().toYaml());
  EXPECT_EQ(lib.metaValue("schema_version"), std::to_string(BehaviorLibrary::kSchemaVersion));
  EXPECT_EQ(lib.integrityCheck(), "ok");
  EXPECT_EQ(lib.experienceCount(setupFilter("sim")), 0);
}

// The knowledge base's own context exponent (meta context_exponent, `kb standard` writes it):
// none in a new library, kept across opens, replaced when set again; a stored value that is not
// a number in [1, 1000] is an InputError naming the library, never a silently wrong ranking.
TEST(BehaviorLibrary, ContextExponentIsStoredCheckedAndReplaced) {
  TempDir dir;
  const std::string path = dir.file("hexapod.ebba");
  { BehaviorLibrary::create(path, hexapodConfig()); }
  {
    BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
    EXPECT_FALSE(lib.contextExponent().has_value());
    EXPECT_EQ(lib.effectiveContextExponent(), kEq52ContextExponent);
    lib.setContextExponent(20.0);
    EXPECT_THROW(lib.setContextExponent(0.5), InputError);
    EXPECT_THROW(lib.setContextExponent(std::nan("")), InputError);
  }
  BehaviorLibrary lib = BehaviorLibrary::open(path, "hexapod");
  ASSERT_TRUE(lib.contextExponent().has_value());
  EXPECT_EQ(*lib.contextExponent(), 20.0);
  EXPECT_EQ(lib.effectiveContextExponent(), 20.0);
  lib.setContextExponent(4.5);
  EXPECT_EQ(*lib.contextExponent(), 4.5);
  for (const char* bad : {"steep", "0.5", "1e9", "nan"}) {
    lib.setMetaValue("context_exponent", bad);
    try {
      (void)lib.contextExponent();
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("context_exponent"), std::string::npos) << e.what();
    }
  }
  lib.clearContextExponent();
  EXPECT_FALSE(lib.contextExponent().has_value());
}

TEST(BehaviorLibrary, StoresQueriesAndSharesBehaviorRows) {
  TempDir dir;
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("kb.ebba"), hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  control::Behavior other = def;
  other[Param::t_cycle] = 3.0;
  std::vector<Experience> stored;
  for (int i = 0; i < 4; ++i) {
    Experience e = sampleExperience(i, i == 2 ? other : def);
    if (i == 3) {
      e.session = "s2";
      e.track = "outdoor";
      e.p[int(PerformanceFeature::epd)] = std::nan("");  // stored as NULL
    }
    EXPECT_EQ(lib.store(e), i + 1);
    stored.push_back(e);
  }
  const auto all = lib.experiences(setupFilter("sim"));
  ASSERT_EQ(all.size(), 4u);
  for (int i = 0; i < 4; ++i) expectSameExperience(stored[i], all[i]);
  EXPECT_EQ(all[0].robot, "hexapod");
  EXPECT_EQ(all[0].behavior_id, all[1].behavior_id);  // same 19 values, one row
  EXPECT_EQ(all[0].behavior_id, all[3].behavior_id);
  EXPECT_NE(all[0].behavior_id, all[2].behavior_id);

  ExperienceFilter f = setupFilter("sim");
  f.session = "s2";
  EXPECT_EQ(lib.experienceCount(f), 1);
  f = setupFilter("sim");
  f.track = "indoor";
  EXPECT_EQ(lib.experienceCount(f), 3);
  f.operator_name = "op2";
  EXPECT_EQ(lib.experienceCount(f), 0);
  f = setupFilter("sim");
  f.limit = 2;
  EXPECT_EQ(lib.experiences(f).size(), 2u);
  f = setupFilter("sim");
  f.selection = Selection::Auto;
  EXPECT_EQ(lib.experienceCount(f), 0);
}

TEST(BehaviorLibrary, RejectsExperiencesItCannotHold) {
  TempDir dir;
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("kb.ebba"), hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  auto expectRejected = [&](Experience e, const std::string& what) {
    try {
      lib.store(e);
      ADD_FAILURE() << "stored: " << what;
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(what), std::string::npos) << err.what();
    }
  };
  Experience e = sampleExperience(0, def);
  e.robot = "quadruped";
  expectRejected(e, "robot 'quadruped'");
  e = sampleExperience(0, def);
  e.setup = "moon";
  expectRejected(e, "unknown setup 'moon'");
  e = sampleExperience(0, def);
  e.motion_controller = "zmp";
  expectRejected(e, "unknown motion controller 'zmp'");
  e = sampleExperience(0, def);
  e.b[Param::t_cycle] = std::nan("");
  expectRejected(e, "t_cycle");
  e = sampleExperience(0, def);
  e.wall_time = "yesterday";
  expectRejected(e, "ISO-8601");
  EXPECT_EQ(lib.experienceCount(setupFilter("sim")), 0);
}

TEST(BehaviorLibrary, SetupsNeverMixUnlessAsked) {
  TempDir dir;
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("kb.ebba"), hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  for (int i = 0; i < 5; ++i) {
    Experience e = sampleExperience(i, def);
    e.setup = i < 3 ? "sim" : "real";
    lib.store(e);
  }
  EXPECT_THROW(lib.experiences(ExperienceFilter{}), InputError);
  EXPECT_THROW(lib.stats(ExperienceFilter{}), InputError);
  const auto sim = lib.experiences(setupFilter("sim"));
  ASSERT_EQ(sim.size(), 3u);
  for (const auto& e : sim) EXPECT_EQ(e.setup, "sim");
  const auto real = lib.experiences(setupFilter("real"));
  ASSERT_EQ(real.size(), 2u);
  for (const auto& e : real) EXPECT_EQ(e.setup, "real");
  ExperienceFilter all;
  all.all_setups = true;
  EXPECT_EQ(lib.experienceCount(all), 5);
  EXPECT_EQ(lib.setupsInUse(), (std::vector<std::string>{"real", "sim"}));
  const auto kbs = lib.knowledgeBases(all);
  ASSERT_EQ(kbs.size(), 2u);
  EXPECT_EQ(knowledgeBaseId(lib.config(), kbs[0]), "SRM_Op1");
  EXPECT_EQ(knowledgeBaseId(lib.config(), kbs[1]), "SSM_Op1");
}

TEST(BehaviorLibrary, KnowledgeBaseIdsFollowTable41) {
  const LibraryConfig quad = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  EXPECT_EQ(knowledgeBaseId(quad, {"sim", "walk", "cpg", Selection::Auto, "walk"}), "CSA_Walk");
  EXPECT_EQ(knowledgeBaseId(quad, {"real", "walk", "cpg", Selection::Manual, "exp"}), "CRM_Exp");
  EXPECT_EQ(knowledgeBaseId(hexapodConfig(), {"sim", "walk", "cpg", Selection::Manual, "InOp1"}),
            "SSM_InOp1");
  EXPECT_EQ(knowledgeBaseId(hexapodConfig(), {"sim", "walk", "cpg", Selection::Manual, ""}), "SSM");
}

// A small knowledge base whose Table 4.1 columns are computed by hand.
TEST(BehaviorLibrary, StatsMatchHandCountedColumns) {
  TempDir dir;
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("kb.ebba"), hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  control::Behavior b2 = def, b3 = def;
  b2[Param::t_cycle] = 3.0;        // op1 varies t_cycle ...
  b3[Param::step_length_x] = 0.1;  // ... op2 varies step_length_x and turn_rate
  b3[Param::turn_rate] = 0.1;
  // op1: behaviors def, b2, def (3 experiences, 2 behaviors); slope_x varies; 2 + 2 + 3 s.
  Experience e = sampleExperience(0, def);
  lib.store(e);
  e = sampleExperience(1, b2);
  lib.store(e);
  e = sampleExperience(2, def);
  e.cycle_duration = 3.0;
  lib.store(e);
  // op2: def and b3 (2 experiences, 2 behaviors); context constant; vibration never recorded.
  for (const control::Behavior& b : {def, b3}) {
    e = sampleExperience(0, b);
    e.label = e.operator_name = "op2";
    e.p[int(PerformanceFeature::vibration)] = std::nan("");
    e.cycle_duration = 1800.0;
    lib.store(e);
  }
  const auto rows = lib.statsPerKnowledgeBase(setupFilter("sim"));
  ASSERT_EQ(rows.size(), 2u);
  const KnowledgeBaseStats& op1 = rows[0];
  EXPECT_EQ(op1.id, "SSM_Op1");
  EXPECT_EQ(op1.B, 1);
  EXPECT_EQ(op1.Z, 1);
  EXPECT_EQ(op1.A, 10);
  EXPECT_EQ(op1.experiences, 3);
  EXPECT_EQ(op1.behaviors, 2);
  EXPECT_DOUBLE_EQ(op1.avg_evaluations, 1.5);
  EXPECT_DOUBLE_EQ(op1.hours, 7.0 / 3600.0);
  const KnowledgeBaseStats& op2 = rows[1];
  EXPECT_EQ(op2.id, "SSM_Op2");
  EXPECT_EQ(op2.B, 2);
  EXPECT_EQ(op2.Z, 0);
  EXPECT_EQ(op2.A, 9);
  EXPECT_EQ(op2.experiences, 2);
  EXPECT_EQ(op2.behaviors, 2);
  EXPECT_DOUBLE_EQ(op2.avg_evaluations, 1.0);
  EXPECT_DOUBLE_EQ(op2.hours, 1.0);
  const KnowledgeBaseStats total = lib.stats(setupFilter("sim"));
  EXPECT_EQ(total.B, 3);
  EXPECT_EQ(total.Z, 1);
  EXPECT_EQ(total.A, 10);
  EXPECT_EQ(total.experiences, 5);
  EXPECT_EQ(total.behaviors, 3);  // def is shared by op1 and op2
  EXPECT_DOUBLE_EQ(total.avg_evaluations, 5.0 / 3.0);
  EXPECT_DOUBLE_EQ(total.hours, 3607.0 / 3600.0);
}

// Thesis 4.4.2: five operator knowledge bases merged into one (SSM_In).
TEST(BehaviorLibrary, MergeOfFiveOperatorsAddsUp) {
  TempDir dir;
  const control::Behavior def = hexapodConfig().behavior.defaults();
  std::int64_t sum = 0;
  std::set<double> t_cycles;
  for (int op = 1; op <= 5; ++op) {
    BehaviorLibrary lib =
        BehaviorLibrary::create(dir.file("op" + std::to_string(op) + ".ebba"), hexapodConfig());
    for (int i = 0; i < op + 2; ++i) {
      control::Behavior b = def;  // every operator evaluates the default plus its own gaits
      if (i % 2 == 1) b[Param::t_cycle] = 2.0 + 0.25 * op + 0.0625 * i;
      t_cycles.insert(b[Param::t_cycle]);
      Experience e = sampleExperience(i, b);
      e.label = e.operator_name = "op" + std::to_string(op);
      e.session = "s" + std::to_string(op);
      lib.store(e);
      ++sum;
    }
  }
  BehaviorLibrary merged = BehaviorLibrary::create(dir.file("in.ebba"), hexapodConfig());
  std::int64_t added = 0;
  for (int op = 1; op <= 5; ++op)
    added += merged.mergeFrom(dir.file("op" + std::to_string(op) + ".ebba"));
  EXPECT_EQ(added, sum);
  const KnowledgeBaseStats total = merged.stats(setupFilter("sim"));
  EXPECT_EQ(total.experiences, sum);
  EXPECT_EQ(total.behaviors, static_cast<std::int64_t>(t_cycles.size()));  // deduplicated
  const auto rows = merged.statsPerKnowledgeBase(setupFilter("sim"));
  ASSERT_EQ(rows.size(), 5u);
  std::int64_t rowSum = 0;
  for (int op = 1; op <= 5; ++op) {
    EXPECT_EQ(rows[op - 1].id, "SSM_Op" + std::to_string(op));
    EXPECT_EQ(rows[op - 1].experiences, op + 2);
    rowSum += rows[op - 1].experiences;
    ExperienceFilter f = setupFilter("sim");
    f.operator_name = "op" + std::to_string(op);
    f.session = "s" + std::to_string(op);
    EXPECT_EQ(merged.experienceCount(f), op + 2);  // operator and session kept
  }
  EXPECT_EQ(rowSum, sum);
  EXPECT_THROW(merged.mergeFrom(dir.file("in.ebba")), InputError);  // into itself
}

TEST(BehaviorLibrary, OpeningAnotherRobotsLibraryIsAnError) {
  TempDir dir;
  const LibraryConfig quad = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  { BehaviorLibrary::create(dir.file("quad.ebba"), quad); }
  try {
    BehaviorLibrary::open(dir.file("quad.ebba"), "hexapod");
    ADD_FAILURE() << "opened";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("quad.ebba"));
    EXPECT_NE(std::string(e.what()).find("for robot 'quadruped', not 'hexapod'"), std::string::npos)
        << e.what();
  }
  BehaviorLibrary hex = BehaviorLibrary::create(dir.file("hex.ebba"), hexapodConfig());
  EXPECT_THROW(hex.mergeFrom(dir.file("quad.ebba")), InputError);
}

TEST(BehaviorLibrary, NewerSchemaAndForeignFilesAreClearErrors) {
  TempDir dir;
  const std::string path = dir.file("kb.ebba");
  { BehaviorLibrary::create(path, hexapodConfig()); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value = '99' WHERE key = 'schema_version'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  try {
    BehaviorLibrary::open(path);
    ADD_FAILURE() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("version 99 is newer"), std::string::npos) << e.what();
  }
  const std::string junk = dir.file("junk.ebba");
  std::ofstream(junk) << "robot: hexapod\nthis is not a database, but it is long enough to be "
                         "read as one page header by SQLite..........................\n";
  try {
    BehaviorLibrary::open(junk);
    ADD_FAILURE() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not an EBBA behavior library"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(BehaviorLibrary::open(dir.file("missing.ebba")), InputError);
}

}  // namespace
}  // namespace ebba::adaptation
