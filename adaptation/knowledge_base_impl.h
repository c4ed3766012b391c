// Internal to the BehaviorLibrary sources (knowledge_base*.cpp): the open SQLite file with its
// reused prepared statements, and the SQL helpers they share. Not part of the public API.
#pragma once

#include <sqlite3.h>

#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "adaptation/knowledge_base.h"
#include "adaptation/sqlite_statement.h"
#include "core/input_error.h"
#include "core/text.h"

namespace ebba::adaptation::kb_detail {

using control::kBehaviorSize;
using control::paramInfo;

inline std::string behaviorColumns(const std::string& prefix = "") {
  std::string s;
  for (int i = 0; i < kBehaviorSize; ++i) s += (i ? ", " : "") + prefix + paramInfo()[i].name;
  return s;
}

inline std::string featureColumns(const std::string& prefix = "") {
  std::string s;
  for (const auto& f : contextInfo()) s += (s.empty() ? "" : ", ") + prefix + f.name;
  for (const auto& f : performanceInfo()) s += ", " + prefix + f.name;
  return s;
}

inline std::string placeholders(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += i ? ", ?" : "?";
  return s;
}

inline bool hasControlChar(const std::string& s) {
  for (unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) return true;
  }
  return false;
}

inline std::string joinNames(const std::vector<std::string>& v) {
  return joinText(v, ", ", "none");
}

}  // namespace ebba::adaptation::kb_detail

namespace ebba::adaptation {

using namespace kb_detail;

struct BehaviorLibrary::Impl {
  std::string path;
  sqlite3* db = nullptr;
  LibraryConfig config;
  std::map<std::string, std::int64_t> setup_ids, action_ids, mc_ids;
  std::map<KnowledgeBaseKey, std::int64_t> kb_ids;
  std::map<std::pair<std::string, std::string>, std::int64_t> session_ids;
  SqliteStatement ins_behavior, sel_behavior, ins_kb, sel_kb, ins_session, sel_session,
      ins_experience;

  ~Impl() {
    // close_v2 defers the close until the statement members are finalized.
    if (db) sqlite3_close_v2(db);
  }

  void exec(const std::string& sql) { sqliteExec(db, sql, path); }

  std::string meta(const std::string& key) {
    SqliteStatement s(db, "SELECT value FROM meta WHERE key = ?", path);
    s.bind(1, key);
    return s.step() ? s.getText(0) : std::string();
  }

  void loadNames(const char* table, std::map<std::string, std::int64_t>* ids) {
    SqliteStatement s(db, std::string("SELECT id, name FROM ") + table, path);
    while (s.step()) (*ids)[s.getText(1)] = s.getInt(0);
  }

  void prepare() {
    ins_behavior = SqliteStatement(db,
                                   "INSERT OR IGNORE INTO behaviors(" + behaviorColumns() +
                                       ") VALUES(" + placeholders(kBehaviorSize) + ")",
                                   path);
    std::string where;
    for (int i = 0; i < kBehaviorSize; ++i) {
      where += std::string(i ? " AND " : "") + paramInfo()[i].name + " = ?";
    }
    sel_behavior = SqliteStatement(db, "SELECT id FROM behaviors WHERE " + where, path);
    ins_kb = SqliteStatement(db,
                             "INSERT OR IGNORE INTO knowledge_bases(setup_id, action_id, "
                             "motion_controller_id, selection, label) VALUES(?, ?, ?, ?, ?)",
                             path);
    sel_kb = SqliteStatement(db,
                             "SELECT id FROM knowledge_bases WHERE setup_id = ? AND action_id = ? "
                             "AND motion_controller_id = ? AND selection = ? AND label = ?",
                             path);
    ins_session =
        SqliteStatement(db, "INSERT OR IGNORE INTO sessions(name, operator) VALUES(?, ?)", path);
    sel_session =
        SqliteStatement(db, "SELECT id FROM sessions WHERE name = ? AND operator = ?", path);
    ins_experience = SqliteStatement(
        db,
        "INSERT INTO experiences(knowledge_base_id, behavior_id, session_id, track, wall_time, "
        "sim_time, cycle_duration, " +
            featureColumns() + ") VALUES(" + placeholders(7 + kContextSize + kPerformanceSize) +
            ")",
        path);
  }

  std::int64_t knowledgeBaseId(const Experience& e) {
    const KnowledgeBaseKey key{e.setup, e.action, e.motion_controller, e.selection, e.label};
    if (auto it = kb_ids.find(key); it != kb_ids.end()) return it->second;
    for (SqliteStatement* s : {&ins_kb, &sel_kb}) {
      s->reset();
      s->bind(1, setup_ids.at(e.setup))
          .bind(2, action_ids.at(e.action))
          .bind(3, mc_ids.at(e.motion_controller))
          .bind(4, std::string(selectionName(e.selection)))
          .bind(5, e.label);
    }
    ins_kb.run();
    if (!sel_kb.step()) sqliteFail(db, path, "knowledge base row missing");
    const std::int64_t id = sel_kb.getInt(0);
    sel_kb.reset();  // an unreset statement keeps a read snapshot open across the commit
    return kb_ids[key] = id;
  }

  std::int64_t sessionId(const Experience& e) {
    const auto key = std::make_pair(e.session, e.operator_name);
    if (auto it = session_ids.find(key); it != session_ids.end()) return it->second;
    for (SqliteStatement* s : {&ins_session, &sel_session}) {
      s->reset();
      s->bind(1, e.session).bind(2, e.operator_name);
    }
    ins_session.run();
    if (!sel_session.step()) sqliteFail(db, path, "session row missing");
    const std::int64_t id = sel_session.getInt(0);
    sel_session.reset();
    return session_ids[key] = id;
  }

  // Repeated evaluations of one behavior share its row (UNIQUE over the 19 values).
  std::int64_t behaviorId(const control::Behavior& b) {
    ins_behavior.reset();
    sel_behavior.reset();
    for (int i = 0; i < kBehaviorSize; ++i) {
      const double v = b[i] == 0.0 ? 0.0 : b[i];  // -0 and 0 are one behavior
      ins_behavior.bind(i + 1, v);
      sel_behavior.bind(i + 1, v);
    }
    ins_behavior.run();
    if (sqlite3_changes(db) == 1) return sqlite3_last_insert_rowid(db);
    if (!sel_behavior.step()) sqliteFail(db, path, "behavior row missing");
    const std::int64_t id = sel_behavior.getInt(0);
    sel_behavior.reset();
    return id;
  }

  // Inside a transaction.
  std::int64_t insert(const Experience& e) {
    const std::int64_t kb = knowledgeBaseId(e), session = sessionId(e), behavior = behaviorId(e.b);
    SqliteStatement& s = ins_experience;
    s.reset();
    s.bind(1, kb).bind(2, behavior).bind(3, session).bind(4, e.track);
    s.bind(5, e.wall_time.empty() ? isoUtcNow() : e.wall_time);
    s.bind(6, e.sim_time).bind(7, e.cycle_duration);
    int c = 8;
    // Non-finite features (e.g. no sample in the cycle) are stored as NULL and read back as NaN.
    for (double v : e.z) s.bind(c++, std::isfinite(v) ? v : std::nan(""));
    for (double v : e.p) s.bind(c++, std::isfinite(v) ? v : std::nan(""));
    s.run();
    return sqlite3_last_insert_rowid(db);
  }

  template <typename F>
  void transaction(F&& body) {
    exec("BEGIN IMMEDIATE");
    try {
      body();
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      kb_ids.clear();  // rows created in the rolled-back transaction are gone
      session_ids.clear();
      throw;
    }
  }

  // WHERE clause over experience_rows for a filter; values to bind in `binds`.
  std::string where(const ExperienceFilter& f, std::vector<std::string>* binds) const {
    if (f.setup.empty() && !f.all_setups) {
      throw InputError(
          path, 0,
          "experiences of different setups never mix: choose a setup (the library "
          "declares " +
              [&] {
                std::vector<std::string> n;
                for (const auto& s : config.setups) n.push_back(s.name);
                return joinNames(n);
              }() +
              ") or ask for all setups");
    }
    std::string w = " WHERE 1";
    auto add = [&](const char* column, const std::string& value) {
      if (value.empty()) return;
      w += std::string(" AND ") + column + " = ?";
      binds->push_back(value);
    };
    add("setup", f.setup);
    add("action", f.action);
    add("motion_controller", f.motion_controller);
    add("operator", f.operator_name);
    add("session", f.session);
    add("track", f.track);
    add("label", f.label);
    if (f.selection) add("selection", selectionName(*f.selection));
    return w;
  }
};

}  // namespace ebba::adaptation
