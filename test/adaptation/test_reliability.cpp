// Bad input to the adaptation layer's files, as a user's mistake or a hostile file would give it:
// merge all-or-nothing and idempotent, damaged libraries, text in number cells, behavior values
// outside the limits, bit flips in model files and CSV exports, and locale-independent numbers.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <clocale>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "adaptation/csv_matrix.h"
#include "adaptation/experience_csv.h"
#include "adaptation/knowledge_base.h"
#include "adaptation/performance_model.h"
#include "adaptation/sogpr.h"
#include "core/checksum.h"
#include "core/input_error.h"
#include "core/number_text.h"
#include "core/yaml_reader.h"
#include "kb_test_util.h"

namespace ebba::adaptation {
namespace {

using test::sampleExperience;
using test::TempDir;

const LibraryConfig& hexapodConfig() {
  static const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  return c;
}

ExperienceFilter all() {
  ExperienceFilter f;
  f.all_setups = true;
  return f;
}

std::string readAll(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const std::string& p, const std::string& s) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << s;
}

// One integer a query returns (its first column of its first row).
long long sqlInteger(const std::string& path, const std::string& query) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, query.c_str(), -1, &st, nullptr);
  const long long v = sqlite3_step(st) == SQLITE_ROW ? sqlite3_column_int64(st, 0) : -1;
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

void sql(const std::string& path, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, &err), SQLITE_OK)
      << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

template <typename F>
std::string inputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// A library with `n` distinct experiences of operator `op`.
void makeLibrary(const std::string& path, int n, const std::string& op) {
  BehaviorLibrary lib = BehaviorLibrary::create(path, hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  for (int i = 0; i < n; ++i) {
    Experience e = sampleExperience(i, def);
    e.operator_name = op;
    lib.store(e);
  }
}

// ---- kb merge: all or nothing over all sources, and idempotent ------------------------------

TEST(Reliability, MergeWithABadSourceWritesNothingAndARetryDoesNotDouble) {
  TempDir dir;
  makeLibrary(dir.file("a.ebba"), 6, "op1");
  makeLibrary(dir.file("b.ebba"), 6, "op2");
  writeAll(dir.file("bad.ebba"), std::string(4096, 'x'));
  BehaviorLibrary into = BehaviorLibrary::create(dir.file("x.ebba"), hexapodConfig());
  // The bad source comes last: nothing of a (read first) may be written.
  const std::string msg = inputErrorOf([&] {
    into.mergeFrom(std::vector<std::string>{dir.file("a.ebba"), dir.file("bad.ebba")});
  });
  EXPECT_NE(msg.find("bad.ebba"), std::string::npos) << msg;
  EXPECT_EQ(into.experienceCount(all()), 0);
  // The retry with the bad file fixed: 12 rows, and again: still 12.
  auto counts = into.mergeFrom(std::vector<std::string>{dir.file("a.ebba"), dir.file("b.ebba")});
  EXPECT_EQ(counts.total_added, 12);
  EXPECT_EQ(into.experienceCount(all()), 12);
  counts = into.mergeFrom(std::vector<std::string>{dir.file("a.ebba"), dir.file("b.ebba")});
  EXPECT_EQ(counts.total_added, 0);
  EXPECT_EQ(counts.total_skipped, 12);
  ASSERT_EQ(counts.skipped.size(), 2u);
  EXPECT_EQ(counts.skipped[0], 6);
  EXPECT_EQ(into.experienceCount(all()), 12);
  // The same source twice in one merge counts once.
  BehaviorLibrary y = BehaviorLibrary::create(dir.file("y.ebba"), hexapodConfig());
  EXPECT_EQ(
      y.mergeFrom(std::vector<std::string>{dir.file("a.ebba"), dir.file("a.ebba")}).total_added, 6);
}

TEST(Reliability, IdentityIsTheContentNotTheRow) {
  const control::Behavior def = hexapodConfig().behavior.defaults();
  const Experience a = sampleExperience(1, def);
  Experience b = a;
  b.id = 99;
  b.behavior_id = 7;
  b.track = "elsewhere";  // not part of the identity
  EXPECT_EQ(experienceIdentity(a, "hexapod"), experienceIdentity(b, "hexapod"));
  for (int field = 0; field < 8; ++field) {
    Experience c = a;
    switch (field) {
      case 0:
        c.b[control::Param::t_cycle] += 1e-12;
        break;
      case 1:
        c.z[0] = std::nextafter(c.z[0], 1e9);
        break;
      case 2:
        c.p[3] = std::nan("");
        break;
      case 3:
        c.setup = "real";
        break;
      case 4:
        c.operator_name = "op2";
        break;
      case 5:
        c.session = "s2";
        break;
      case 6:
        c.wall_time = "2024-05-01T12:00:00.001Z";
        break;
      case 7:
        c.sim_time += 0.5;
        break;
    }
    EXPECT_NE(experienceIdentity(a, "hexapod"), experienceIdentity(c, "hexapod")) << field;
  }
  Experience other = a;
  other.robot = "quadruped";
  EXPECT_NE(experienceIdentity(a, "hexapod"), experienceIdentity(other, "hexapod"));
}

TEST(Reliability, ImportTwiceAddsNothingTheSecondTime) {
  TempDir dir;
  makeLibrary(dir.file("a.ebba"), 5, "op1");
  const BehaviorLibrary a = BehaviorLibrary::open(dir.file("a.ebba"));
  exportExperienceCsv(a, all(), dir.file("a.csv"));
  BehaviorLibrary b = BehaviorLibrary::create(dir.file("b.ebba"), hexapodConfig());
  EXPECT_EQ(importExperienceCsv(b, dir.file("a.csv")), 5);
  EXPECT_EQ(importExperienceCsv(b, dir.file("a.csv")), 0);
  EXPECT_EQ(b.experienceCount(all()), 5);
}

// ---- values out of range or of the wrong type -----------------------------------------------

TEST(Reliability, ImportRefusesBehaviorValuesOutsideTheLimits) {
  TempDir dir;
  BehaviorLibrary lib = BehaviorLibrary::create(dir.file("kb.ebba"), hexapodConfig());
  const control::Behavior def = hexapodConfig().behavior.defaults();
  Experience e = sampleExperience(0, def);
  e.b[control::Param::body_shift_z] = 1e308;
  std::ostringstream csv;
  writeExperienceCsv(csv, {e});
  writeAll(dir.file("far.csv"), csv.str());
  try {
    importExperienceCsv(lib, dir.file("far.csv"));
    ADD_FAILURE() << "imported";
  } catch (const InputError& err) {
    EXPECT_EQ(err.line(), 2);
    EXPECT_NE(std::string(err.what()).find("body_shift_z = 1e+308 is outside"), std::string::npos)
        << err.what();
  }
  EXPECT_EQ(lib.experienceCount(all()), 0);
}

TEST(Reliability, TextInANumberCellIsAnErrorNotZero) {
  TempDir dir;
  makeLibrary(dir.file("kb.ebba"), 2, "op1");
  sql(dir.file("kb.ebba"), "UPDATE behaviors SET t_cycle = 'fast'");
  sql(dir.file("kb.ebba"), "UPDATE experiences SET velocity_x = 'abc' WHERE id = 2");
  const BehaviorLibrary lib = BehaviorLibrary::open(dir.file("kb.ebba"));
  const std::string msg = inputErrorOf([&] { lib.experiences(all()); });
  EXPECT_NE(msg.find("kb.ebba"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'t_cycle' holds 'fast', not a number"), std::string::npos) << msg;
}

// ---- damaged libraries ----------------------------------------------------------------------

TEST(Reliability, MissingTableMalformedVersionAndCorruptPagesAreClearErrors) {
  TempDir dir;
  const std::string p = dir.file("kb.ebba");
  makeLibrary(p, 3, "op1");
  sql(p, "PRAGMA wal_checkpoint(TRUNCATE)");
  const std::string good = readAll(p);

  sql(p, "DROP VIEW experience_rows");
  std::string msg = inputErrorOf([&] { BehaviorLibrary::open(p); });
  EXPECT_NE(msg.find(p + ": not an EBBA behavior library"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'experience_rows' is missing"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("SELECT"), std::string::npos) << msg;  // no raw SQL

  writeAll(p, good);
  sql(p, "UPDATE meta SET value = 'abc' WHERE key = 'schema_version'");
  msg = inputErrorOf([&] { BehaviorLibrary::open(p); });
  EXPECT_NE(msg.find("schema_version 'abc' is not a version number"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("stoi"), std::string::npos) << msg;

  // Overwrite the header of the experiences' B-tree page: damage that only reading the pages
  // finds (the schema and meta pages are intact).
  writeAll(p, good);
  const long long page =
      sqlInteger(p, "SELECT rootpage FROM sqlite_master WHERE name = 'experiences'");
  const long long pageSize = sqlInteger(p, "PRAGMA page_size");
  ASSERT_GT(page, 1);
  std::string bad = good;
  const size_t start = static_cast<size_t>((page - 1) * pageSize);
  ASSERT_LT(start + 16, bad.size());
  for (size_t i = start; i < start + 16; ++i) bad[i] = '\x5a';
  writeAll(p, bad);
  std::remove((p + "-wal").c_str());
  std::remove((p + "-shm").c_str());
  msg = inputErrorOf([&] { BehaviorLibrary::open(p); });
  EXPECT_NE(msg.find(p + ": not an EBBA behavior library, or a damaged one"), std::string::npos)
      << msg;
}

TEST(Reliability, AnotherRobotsLibraryIsAWrongRobotError) {
  TempDir dir;
  const LibraryConfig quad = LibraryConfig::loadFile(LibraryConfig::fileFor("quadruped"));
  { BehaviorLibrary::create(dir.file("quad.ebba"), quad); }
  try {
    BehaviorLibrary::open(dir.file("quad.ebba"), "hexapod");
    ADD_FAILURE() << "opened";
  } catch (const WrongRobotError& e) {
    EXPECT_EQ(e.libraryRobot(), "quadruped");
    EXPECT_EQ(e.expectedRobot(), "hexapod");
    EXPECT_EQ(e.file(), dir.file("quad.ebba"));
  }
}

// ---- model files: every single-byte change is refused ---------------------------------------

Sogpr smallModel() {
  SogprOptions o;
  o.budget = 8;
  GpHyperparameters h;
  h.signal_std = 0.5;
  h.noise_std = 0.1;
  Sogpr m(2, 2, o, h);
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector2d x(0.1 * i, std::sin(i)), y(std::cos(i), 0.5 * i);
    m.learn(x, y);
  }
  return m;
}

TEST(Reliability, EveryBitFlipOfASogprFileIsRefused) {
  TempDir dir;
  const std::string p = dir.file("m.sogpr");
  smallModel().save(p);
  const std::string good = readAll(p);
  EXPECT_NO_THROW(Sogpr::load(p));
  int refused = 0, total = 0;
  for (size_t i = 0; i < good.size(); i += 7) {
    for (int bit : {0, 5}) {
      std::string bad = good;
      bad[i] = static_cast<char>(bad[i] ^ (1 << bit));
      writeAll(p, bad);
      ++total;
      try {
        Sogpr::load(p);
      } catch (const InputError& e) {
        ++refused;
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
      }
    }
  }
  EXPECT_EQ(refused, total);
}

TEST(Reliability, EveryByteChangeOfAPerformanceModelIsRefused) {
  // The model the fuzz corpus ships (ebba model train on 30 hexapod experiences).
  const std::string shipped =
      std::string(EBBA_FUZZ_CORPUS_DIR) + "/performance_model/model30.pmodel";
  const std::string good = readAll(shipped);
  ASSERT_GT(good.size(), 1000u);
  EXPECT_NO_THROW(PerformanceModel::load(shipped, "hexapod"));
  TempDir dir;
  const std::string p = dir.file("m.pmodel");
  int refused = 0, total = 0;
  for (size_t i = 0; i < good.size(); i += 11) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    writeAll(p, bad);
    ++total;
    try {
      PerformanceModel::load(p);
    } catch (const InputError& e) {
      ++refused;
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(refused, total);
  // A byte count far beyond the file, with a valid checksum (a crafted file): refused before
  // allocating, naming the block.
  std::string body = good.substr(0, good.rfind("checksum crc64 "));
  const size_t at = body.find("\nconfig ");
  ASSERT_NE(at, std::string::npos);
  body.replace(at + 8, body.find('\n', at + 1) - at - 8, "999999999999");
  writeAll(p, body + "checksum crc64 " + crc64Hex(crc64(body)) + "\n");
  const std::string msg = inputErrorOf([&] { PerformanceModel::load(p); });
  EXPECT_NE(msg.find("the config block says 999999999999 bytes"), std::string::npos) << msg;
}

TEST(Reliability, HugeSizeFieldsAreRefusedBeforeAllocating) {
  TempDir dir;
  const std::string p = dir.file("m.sogpr");
  smallModel().save(p);
  std::string bytes = readAll(p);
  // d, a, M, n follow the magic and the version: claim a budget of 3e9 (as int32: negative) and
  // then the largest allowed budget with a size that the file is far too short for.
  const std::int32_t huge = 2000000000;
  std::memcpy(&bytes[8 + 4 + 8], &huge, 4);
  writeAll(p, bytes);
  EXPECT_NE(inputErrorOf([&] { Sogpr::load(p); }).find("bad budget"), std::string::npos);
  const std::int32_t budget = 5000, size = 5000;
  std::memcpy(&bytes[8 + 4 + 8], &budget, 4);
  std::memcpy(&bytes[8 + 4 + 12], &size, 4);
  writeAll(p, bytes);
  EXPECT_NE(inputErrorOf([&] { Sogpr::load(p); }).find("truncated"), std::string::npos);
}

TEST(Reliability, ExportedCsvCarriesAChecksumOfItsBody) {
  TempDir dir;
  makeLibrary(dir.file("a.ebba"), 3, "op1");
  const BehaviorLibrary a = BehaviorLibrary::open(dir.file("a.ebba"));
  exportExperienceCsv(a, all(), dir.file("a.csv"));
  const std::string good = readAll(dir.file("a.csv"));
  ASSERT_EQ(good.rfind("# EBBA experiences; crc64 of the lines below: ", 0), 0u) << good;
  // A changed digit in a data row, and a cut-off file: both refused on line 1.
  std::string changed = good;
  const size_t pos = changed.rfind("0.5");
  ASSERT_NE(pos, std::string::npos);
  changed[pos + 2] = '6';
  for (const std::string& bad : {changed, good.substr(0, good.size() - 40)}) {
    writeAll(dir.file("b.csv"), bad);
    BehaviorLibrary b = BehaviorLibrary::create(dir.file("b.ebba"), hexapodConfig());
    try {
      importExperienceCsv(b, dir.file("b.csv"));
      ADD_FAILURE() << "imported";
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 1);
      EXPECT_NE(std::string(e.what()).find("checksum mismatch"), std::string::npos) << e.what();
    }
    EXPECT_EQ(b.experienceCount(all()), 0);
    std::filesystem::remove(dir.file("b.ebba"));
  }
  // Without the checksum line (an edited file) it imports.
  writeAll(dir.file("c.csv"), changed.substr(changed.find('\n') + 1));
  BehaviorLibrary c = BehaviorLibrary::create(dir.file("c.ebba"), hexapodConfig());
  EXPECT_EQ(importExperienceCsv(c, dir.file("c.csv")), 3);
}

// ---- numbers do not depend on the locale ----------------------------------------------------

// Sets LC_ALL from a comma-decimal locale for the scope (as QApplication does from LANG).
class CommaLocale {
 public:
  CommaLocale() {
    const char* old = std::setlocale(LC_ALL, nullptr);
    old_ = old ? old : "C";
    ok_ = std::setlocale(LC_ALL, "de_DE.UTF-8") != nullptr;
  }
  ~CommaLocale() { std::setlocale(LC_ALL, old_.c_str()); }
  bool ok() const { return ok_; }

 private:
  std::string old_;
  bool ok_ = false;
};

// Progress lines' durations (kb generate, kb standard, experiment): rounded to the second, hours
// from 3600 s on, "-" for a time left that is not known.
TEST(Reliability, ClockTextRoundsAndMarksUnknownTimes) {
  EXPECT_EQ(formatClock(0.0), "0:00");
  EXPECT_EQ(formatClock(59.4), "0:59");
  EXPECT_EQ(formatClock(59.6), "1:00");
  EXPECT_EQ(formatClock(3599.4), "59:59");
  EXPECT_EQ(formatClock(3725.0), "1:02:05");
  EXPECT_EQ(formatClock(-1.0), "-");
  EXPECT_EQ(formatClock(std::nan("")), "-");
  EXPECT_EQ(formatClock(INFINITY), "-");
}

TEST(Reliability, NumbersReadAndWriteTheSameUnderACommaDecimalLocale) {
  CommaLocale de;
  // ./ebba.sh test generates de_DE.UTF-8 (localedef) before the tests run.
  ASSERT_TRUE(de.ok()) << "the de_DE.UTF-8 locale is missing: localedef -i de_DE -f UTF-8 "
                          "de_DE.UTF-8";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f", 0.5);
  ASSERT_STREQ(buf, "0,5");  // the locale is in force for the C library
  EXPECT_EQ(YamlNode::loadString("x: 0.25\n", "t.yaml")["x"].asDouble(), 0.25);
  EXPECT_EQ(parseDouble("1.5e-3"), 1.5e-3);
  EXPECT_FALSE(parseDouble("0,5").has_value());
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(2.5, 6), "2.5");
  TempDir dir;
  writeAll(dir.file("m.csv"), "0.5, 1.25\n2,3.75\n");
  const Eigen::MatrixXd m = CsvMatrix::load(dir.file("m.csv"));
  EXPECT_EQ(m(0, 1), 1.25);
  EXPECT_EQ(m(1, 1), 3.75);
  // A library configuration and a library written and read back under the locale.
  const LibraryConfig c = LibraryConfig::loadFile(LibraryConfig::fileFor("hexapod"));
  EXPECT_EQ(c.performance_limits[0].max, 0.4);
  makeLibrary(dir.file("kb.ebba"), 2, "op1");
  exportExperienceCsv(BehaviorLibrary::open(dir.file("kb.ebba")), all(), dir.file("kb.csv"));
  EXPECT_NE(readAll(dir.file("kb.csv")).find(",-0.25,0.05,"), std::string::npos);
  BehaviorLibrary b = BehaviorLibrary::create(dir.file("b.ebba"), hexapodConfig());
  EXPECT_EQ(importExperienceCsv(b, dir.file("kb.csv")), 2);
  smallModel().save(dir.file("m.sogpr"));
  EXPECT_NO_THROW(Sogpr::load(dir.file("m.sogpr")));
}

}  // namespace
}  // namespace ebba::adaptation
