#include "adaptation/knowledge_base.h"
#include "adaptation/library_schema.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "adaptation/case_base.h"
#include "adaptation/knowledge_base_impl.h"
#include "adaptation/round_trip.h"
#include "adaptation/sqlite_statement.h"
#include "core/input_error.h"
#include "core/number_text.h"

namespace ebba::adaptation {

using control::kBehaviorSize;
using control::paramInfo;
namespace fs = std::filesystem;

// ---- knowledge-base keys ---------------------------------------------------------------------

namespace {
auto tie(const KnowledgeBaseKey& k) {
  return std::tie(k.setup, k.action, k.motion_controller, k.selection, k.label);
}
}  // namespace

bool KnowledgeBaseKey::operator<(const KnowledgeBaseKey& o) const {
  return tie(*this) < tie(o);
}
bool KnowledgeBaseKey::operator==(const KnowledgeBaseKey& o) const {
  return tie(*this) == tie(o);
}

std::string knowledgeBaseId(const LibraryConfig& config, const KnowledgeBaseKey& key) {
  std::string id(1, config.id_prefix);
  const SetupConfig* s = config.findSetup(key.setup);
  id += s ? s->code
          : static_cast<char>(
                std::toupper(static_cast<unsigned char>(key.setup.empty() ? '?' : key.setup[0])));
  id += key.selection == Selection::Auto ? 'A' : 'M';
  if (!key.label.empty()) {
    std::string label = key.label;
    label[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(label[0])));
    id += "_" + label;
  }
  return id;
}

// ---- the file --------------------------------------------------------------------------------
//
// Durability (DESIGN "Data"): WAL journal with synchronous=FULL and one transaction per
// experience. A commit appends the experience's pages to the WAL and fsyncs it before store()
// returns, so a SIGKILL (or even a power cut) loses at most the experience being written, and the
// next open rolls back any partly written frame (WAL frames carry checksums): the file always
// opens clean. The cost is one fsync per evaluation cycle (about one per second), which is
// negligible; batch imports and merges are one transaction, so one fsync.

namespace {

const char* kSchemaVersionKey = "schema_version";

std::string schemaSql() {
  std::string behaviors, features;
  for (const auto& p : paramInfo()) behaviors += std::string(",\n  ") + p.name + " REAL NOT NULL";
  for (const auto& f : contextInfo()) features += std::string(",\n  ") + f.name + " REAL";
  for (const auto& f : performanceInfo()) features += std::string(",\n  ") + f.name + " REAL";
  return "CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);\n"
         "CREATE TABLE setups(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE);\n"
         "CREATE TABLE actions(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE);\n"
         "CREATE TABLE motion_controllers(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE);\n"
         "CREATE TABLE knowledge_bases(id INTEGER PRIMARY KEY,\n"
         "  setup_id INTEGER NOT NULL REFERENCES setups(id),\n"
         "  action_id INTEGER NOT NULL REFERENCES actions(id),\n"
         "  motion_controller_id INTEGER NOT NULL REFERENCES motion_controllers(id),\n"
         "  selection TEXT NOT NULL CHECK(selection IN ('manual', 'auto')),\n"
         "  label TEXT NOT NULL,\n"
         "  UNIQUE(setup_id, action_id, motion_controller_id, selection, label));\n"
         "CREATE TABLE behaviors(id INTEGER PRIMARY KEY" +
         behaviors + ",\n  UNIQUE(" + behaviorColumns() +
         "));\n"
         "CREATE TABLE sessions(id INTEGER PRIMARY KEY, name TEXT NOT NULL,\n"
         "  operator TEXT NOT NULL, UNIQUE(name, operator));\n"
         "CREATE TABLE experiences(id INTEGER PRIMARY KEY,\n"
         "  knowledge_base_id INTEGER NOT NULL REFERENCES knowledge_bases(id),\n"
         "  behavior_id INTEGER NOT NULL REFERENCES behaviors(id),\n"
         "  session_id INTEGER NOT NULL REFERENCES sessions(id),\n"
         "  track TEXT NOT NULL, wall_time TEXT NOT NULL,\n"
         "  sim_time REAL NOT NULL, cycle_duration REAL NOT NULL" +
         features +
         ");\n"
         "CREATE INDEX experiences_by_knowledge_base ON experiences(knowledge_base_id);\n"
         "CREATE INDEX experiences_by_behavior ON experiences(behavior_id);\n"
         // One readable row per experience, for queries here and for users' own SQL.
         "CREATE VIEW experience_rows AS SELECT e.id AS id,\n"
         "  (SELECT value FROM meta WHERE key = 'robot') AS robot,\n"
         "  s.name AS setup, a.name AS action, m.name AS motion_controller,\n"
         "  k.selection AS selection, k.label AS label, se.operator AS operator,\n"
         "  se.name AS session, e.track AS track, e.wall_time AS wall_time,\n"
         "  e.sim_time AS sim_time, e.cycle_duration AS cycle_duration,\n"
         "  e.behavior_id AS behavior_id, " +
         behaviorColumns("b.") + ", " + featureColumns("e.") +
         "\n"
         "  FROM experiences e JOIN knowledge_bases k ON e.knowledge_base_id = k.id\n"
         "  JOIN setups s ON k.setup_id = s.id JOIN actions a ON k.action_id = a.id\n"
         "  JOIN motion_controllers m ON k.motion_controller_id = m.id\n"
         "  JOIN behaviors b ON e.behavior_id = b.id JOIN sessions se ON e.session_id = se.id;\n" +
         runsTableSql() + runTraceTableSql();
}

}  // namespace

BehaviorLibrary::BehaviorLibrary(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
BehaviorLibrary::BehaviorLibrary(BehaviorLibrary&&) noexcept = default;
BehaviorLibrary& BehaviorLibrary::operator=(BehaviorLibrary&&) noexcept = default;
BehaviorLibrary::~BehaviorLibrary() = default;

const std::string& BehaviorLibrary::path() const {
  return impl_->path;
}
const LibraryConfig& BehaviorLibrary::config() const {
  return impl_->config;
}
std::string BehaviorLibrary::metaValue(const std::string& key) const {
  return impl_->meta(key);
}
void BehaviorLibrary::setMetaValue(const std::string& key, const std::string& value) {
  SqliteStatement s(impl_->db, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)", impl_->path);
  s.bind(1, key);
  s.bind(2, value);
  s.step();
}

std::optional<double> BehaviorLibrary::contextExponent() const {
  const std::string text = impl_->meta("context_exponent");
  if (text.empty()) return std::nullopt;
  const std::optional<double> g = parseDouble(text);
  if (!g || !validContextExponent(*g)) {
    throw InputError(impl_->path, 0,
                     "meta 'context_exponent' is '" + text + "', not a number in [1, 1000]");
  }
  return g;
}

double BehaviorLibrary::effectiveContextExponent() const {
  return contextExponent().value_or(kEq52ContextExponent);
}

void BehaviorLibrary::setContextExponent(double g) {
  if (!validContextExponent(g)) {
    throw InputError(impl_->path, 0,
                     "context exponent " + formatDouble(g) + " is not in [1, 1000]");
  }
  setMetaValue("context_exponent", formatDouble(g));
}

void BehaviorLibrary::clearContextExponent() {
  SqliteStatement s(impl_->db, "DELETE FROM meta WHERE key = 'context_exponent'", impl_->path);
  s.step();
}

BehaviorLibrary BehaviorLibrary::create(const std::string& path, const LibraryConfig& config,
                                        const std::string& config_source) {
  if (fs::exists(path)) throw InputError(path, 0, "a file of that name already exists");
  // Built under a temporary name and renamed into place once complete, so that no reader (a
  // second process, a crash) ever finds a library without its tables.
  const std::string building = path + ".creating-" + std::to_string(::getpid());
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(building.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    const std::string msg = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw InputError(path, 0, "cannot create the library file: " + msg);
  }
  try {
    sqliteExec(db, "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL", path);
    sqliteExec(db, "BEGIN", path);
    sqliteExec(db, schemaSql(), path);
    auto put = [&](const std::string& key, const std::string& value) {
      SqliteStatement s(db, "INSERT INTO meta(key, value) VALUES(?, ?)", path);
      s.bind(1, key).bind(2, value).run();
    };
    put(kSchemaVersionKey, std::to_string(kSchemaVersion));
    put("robot", config.robot);
    put("config", config.toYaml());
    put("config_source", config_source);
    put("created", isoUtcNow());
    auto names = [&](const char* table, const std::vector<std::string>& v) {
      SqliteStatement s(db, std::string("INSERT INTO ") + table + "(name) VALUES(?)", path);
      for (const auto& n : v) {
        s.reset();
        s.bind(1, n).run();
      }
    };
    std::vector<std::string> setups, actions, mcs;
    for (const auto& s : config.setups) setups.push_back(s.name);
    for (const auto& a : config.actions) actions.push_back(a.name);
    for (const auto& m : config.motion_controllers) mcs.push_back(m.name);
    names("setups", setups);
    names("actions", actions);
    names("motion_controllers", mcs);
    sqliteExec(db, "COMMIT", path);
    // Back to a rollback journal for the rename: closing checkpoints and removes the WAL, so
    // the one file holds everything; open() switches to WAL again.
    sqliteExec(db, "PRAGMA journal_mode = DELETE", path);
  } catch (...) {
    sqlite3_close(db);
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(building + suffix, ec);
    throw;
  }
  sqlite3_close(db);
  std::error_code ec;
  if (fs::exists(path)) {
    fs::remove(building, ec);
    throw InputError(path, 0, "a file of that name already exists");
  }
  fs::rename(building, path, ec);
  if (ec) {
    fs::remove(building, ec);
    throw InputError(path, 0, "cannot create the library file: " + ec.message());
  }
  return open(path, config.robot);
}

namespace {
// Every table and view an EBBA library has (schemaSql); a file without one is not a library.
const char* const kLibraryObjects[] = {
    "meta",      "setups",   "actions",     "motion_controllers", "knowledge_bases",
    "behaviors", "sessions", "experiences", "experience_rows"};
// The tables the migrations add: checked once the file is at this program's version.
const char* const kMigratedObjects[] = {"runs", "run_trace"};
}  // namespace

WrongRobotError::WrongRobotError(const std::string& file, const std::string& library_robot,
                                 const std::string& expected_robot)
    : InputError(file, 0,
                 "the library is for robot '" + library_robot + "', not '" + expected_robot +
                     "': choose a library of " + expected_robot +
                     " or create one (ebba kb create --robot " + expected_robot + ")"),
      library_robot_(library_robot),
      expected_robot_(expected_robot) {}

BehaviorLibrary BehaviorLibrary::open(const std::string& path, const std::string& expected_robot) {
  if (!fs::is_regular_file(path)) throw InputError(path, 0, "no such behavior library file");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  if (sqlite3_open_v2(path.c_str(), &impl->db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    throw InputError(path, 0, std::string("cannot open: ") + sqlite3_errmsg(impl->db));
  }
  sqlite3_busy_timeout(impl->db, 5000);  // a recorder and a CLI may share the file
  // SQLite's own errors (a damaged page, a missing table) are std::runtime_errors that quote
  // SQL; for a file a user handed us they become one InputError that names the file.
  const auto damaged = [&](const std::string& what) {
    return InputError(path, 0,
                      "not an EBBA behavior library, or a damaged one: " + what +
                          " (restore the file from a backup, or recover its rows with "
                          "sqlite3 .recover)");
  };
  const auto requireObjects = [&](const auto& names) {
    SqliteStatement obj(impl->db, "SELECT 1 FROM sqlite_master WHERE name = ?", path);
    for (const char* name : names) {
      obj.reset();
      obj.bind(1, std::string(name));
      if (!obj.step()) throw damaged(std::string("its table '") + name + "' is missing");
    }
  };
  try {
    {
      // quick_check reads every page (O(N), without the index cross-checks of
      // integrity_check): damage is found at open, not in the middle of a merge.
      SqliteStatement qc(impl->db, "PRAGMA quick_check", path);
      std::string report;
      int lines = 0;
      while (qc.step() && lines++ < 3) report += (report.empty() ? "" : "; ") + qc.getText(0);
      if (report != "ok") throw damaged("the file is damaged (SQLite quick_check: " + report + ")");
    }
    requireObjects(kLibraryObjects);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error&) {
    // sqlite3_errmsg: "file is not a database", "database disk image is malformed", ...
    throw damaged(sqlite3_errmsg(impl->db));
  }
  try {
    const std::string version = impl->meta(kSchemaVersionKey);
    if (version.empty()) throw damaged("no schema_version in its meta table");
    const auto v = parseInteger(version);
    if (!v || *v < 1) throw damaged("schema_version '" + version + "' is not a version number");
    if (*v > kSchemaVersion) {
      throw InputError(path, 0,
                       "library schema version " + version + " is newer than this program's (" +
                           std::to_string(kSchemaVersion) + "); update EBBA to open it");
    }
    migrateLibrary(impl->db, path, static_cast<int>(*v));
    requireObjects(kMigratedObjects);
    const std::string robot = impl->meta("robot");
    if (!expected_robot.empty() && robot != expected_robot) {
      throw WrongRobotError(path, robot, expected_robot);
    }
    impl->exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON");
    impl->config = LibraryConfig::fromYaml(
        YamlNode::loadString(impl->meta("config"), path + " (stored config)"), nullptr);
    if (impl->config.robot != robot) {
      throw damaged("its configuration is for robot '" + impl->config.robot +
                    "', its meta table says '" + robot + "'");
    }
    impl->loadNames("setups", &impl->setup_ids);
    impl->loadNames("actions", &impl->action_ids);
    impl->loadNames("motion_controllers", &impl->mc_ids);
    impl->prepare();
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error&) {
    throw damaged(sqlite3_errmsg(impl->db));
  }
  return BehaviorLibrary(std::move(impl));
}

// ---- writes ----------------------------------------------------------------------------------

void BehaviorLibrary::validate(const Experience& e) const {
  const LibraryConfig& c = impl_->config;
  if (!e.robot.empty() && e.robot != c.robot) {
    throw InputError("an experience of robot '" + e.robot +
                     "' does not belong in a library of robot '" + c.robot + "'");
  }
  auto declared = [&](const char* what, const std::string& name, bool found,
                      const std::vector<std::string>& all) {
    if (!found) {
      throw InputError(std::string("unknown ") + what + " '" + name + "' (the library declares " +
                       joinNames(all) + ")");
    }
  };
  std::vector<std::string> names;
  for (const auto& s : c.setups) names.push_back(s.name);
  declared("setup", e.setup, c.findSetup(e.setup) != nullptr, names);
  names.clear();
  for (const auto& a : c.actions) names.push_back(a.name);
  const ActionConfig* action = c.findAction(e.action);
  declared("action", e.action, action != nullptr, names);
  bool mc_ok = false;
  for (const auto& m : action->motion_controllers) mc_ok = mc_ok || m == e.motion_controller;
  declared("motion controller", e.motion_controller, mc_ok, action->motion_controllers);
  for (char ch : e.label) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') {
      throw InputError("label '" + e.label + "' may only hold letters, digits, '_' and '-'");
    }
  }
  if (hasControlChar(e.operator_name) || hasControlChar(e.session) || hasControlChar(e.track)) {
    throw InputError("operator, session and track names must not hold control characters");
  }
  for (int i = 0; i < kBehaviorSize; ++i) {
    if (!std::isfinite(e.b[i])) {
      throw InputError(std::string("behavior parameter ") + paramInfo()[i].name +
                       " is not a finite number");
    }
  }
  if (!std::isfinite(e.sim_time)) throw InputError("sim_time is not a finite number");
  if (!std::isfinite(e.cycle_duration) || e.cycle_duration < 0.0) {
    throw InputError("cycle_duration must be a finite number >= 0");
  }
  if (!e.wall_time.empty() && !isIsoUtc(e.wall_time)) {
    throw InputError("wall_time '" + e.wall_time +
                     "' is not ISO-8601 UTC (YYYY-MM-DDTHH:MM:SS[.fff]Z)");
  }
}

std::int64_t BehaviorLibrary::store(const Experience& e) {
  validate(e);
  std::int64_t id = 0;
  impl_->transaction([&] { id = impl_->insert(e); });
  return id;
}

void BehaviorLibrary::storeAll(const std::vector<Experience>& es) {
  for (size_t i = 0; i < es.size(); ++i) {
    try {
      validate(es[i]);
    } catch (const InputError& err) {
      throw InputError("experience " + std::to_string(i) + ": " + err.reason());
    }
  }
  impl_->transaction([&] {
    for (const auto& e : es) impl_->insert(e);
  });
}

void BehaviorLibrary::validateImported(const Experience& e) const {
  validate(e);
  const control::BehaviorSchema& schema = impl_->config.behavior;
  for (int i = 0; i < kBehaviorSize; ++i) {
    const auto& l = schema.limits(i);
    if (e.b[i] < l.min || e.b[i] > l.max) {
      throw InputError(std::string("behavior parameter ") + paramInfo()[i].name + " = " +
                       roundTrip(e.b[i]) + " is outside the library's limits [" + roundTrip(l.min) +
                       ", " + roundTrip(l.max) + "]");
    }
  }
}

// ---- identity, merge and checks --------------------------------------------------------------

namespace {
void appendBits(std::string* s, double v) {
  if (std::isnan(v)) {
    *s += "nan,";
    return;
  }
  *s += roundTrip(v);  // exact bits; -0 -> 0
  *s += ',';
}
void appendText(std::string* s, const std::string& t) {
  *s += std::to_string(t.size());  // length-prefixed: no separator can be faked by a name
  *s += ':';
  *s += t;
}
}  // namespace

std::string experienceIdentity(const Experience& e, const std::string& robot) {
  std::string s;
  appendText(&s, e.robot.empty() ? robot : e.robot);
  appendText(&s, e.setup);
  appendText(&s, e.operator_name);
  appendText(&s, e.session);
  appendText(&s, e.wall_time);
  s += '|';
  appendBits(&s, e.sim_time);
  for (int i = 0; i < kBehaviorSize; ++i) appendBits(&s, e.b[i]);
  for (double v : e.z) appendBits(&s, v);
  for (double v : e.p) appendBits(&s, v);
  return s;
}

namespace {
std::set<std::string> identitiesOf(const BehaviorLibrary& lib) {
  ExperienceFilter all;
  all.all_setups = true;
  std::set<std::string> ids;
  for (const auto& e : lib.experiences(all)) ids.insert(experienceIdentity(e, lib.robot()));
  return ids;
}
}  // namespace

std::int64_t BehaviorLibrary::storeNew(const std::vector<Experience>& es) {
  for (size_t i = 0; i < es.size(); ++i) {
    try {
      validateImported(es[i]);
    } catch (const InputError& err) {
      throw InputError("experience " + std::to_string(i) + ": " + err.reason());
    }
  }
  std::set<std::string> present = identitiesOf(*this);
  std::int64_t added = 0;
  impl_->transaction([&] {
    for (const auto& e : es) {
      // An empty wall time is "now" on store: never the same as one already present.
      if (!e.wall_time.empty() && !present.insert(experienceIdentity(e, robot())).second) continue;
      impl_->insert(e);
      ++added;
    }
  });
  return added;
}

BehaviorLibrary::MergeCounts BehaviorLibrary::mergeFrom(
    const std::vector<std::string>& other_paths) {
  // Read and check every source before the one write transaction: all or nothing.
  std::vector<std::vector<Experience>> sources;
  for (const auto& other_path : other_paths) {
    std::error_code ec;
    if (fs::equivalent(other_path, impl_->path, ec)) {
      throw InputError(other_path, 0, "cannot merge a library into itself");
    }
    const BehaviorLibrary other = open(other_path, robot());
    ExperienceFilter all;
    all.all_setups = true;
    std::vector<Experience> es = other.experiences(all);
    for (const auto& e : es) {
      try {
        validateImported(e);
      } catch (const InputError& err) {
        throw InputError(other_path, 0,
                         "experience " + std::to_string(e.id) + " cannot be merged into " +
                             impl_->path + ": " + err.reason());
      }
    }
    sources.push_back(std::move(es));
  }
  std::set<std::string> present = identitiesOf(*this);
  MergeCounts counts;
  impl_->transaction([&] {
    for (const auto& es : sources) {
      std::int64_t added = 0, skipped = 0;
      for (const auto& e : es) {
        if (!present.insert(experienceIdentity(e, robot())).second) {
          ++skipped;
          continue;
        }
        impl_->insert(e);
        ++added;
      }
      counts.added.push_back(added);
      counts.skipped.push_back(skipped);
      counts.total_added += added;
      counts.total_skipped += skipped;
    }
  });
  return counts;
}

std::int64_t BehaviorLibrary::mergeFrom(const std::string& other_path) {
  return mergeFrom(std::vector<std::string>{other_path}).total_added;
}

}  // namespace ebba::adaptation
