#include "adaptation/library_schema.h"

#include <sqlite3.h>

#include "adaptation/sqlite_statement.h"
#include "core/input_error.h"

namespace ebba::adaptation {

const char* runsTableSql() {
  // One scored run (thesis 5.3.1) per row: the run history travels with the knowledge it
  // scored. Scores in percent; settings is a JSON object of what the run was started with.
  return "CREATE TABLE runs(id INTEGER PRIMARY KEY,\n"
         "  started TEXT NOT NULL, robot TEXT NOT NULL, track TEXT NOT NULL,\n"
         "  operator TEXT NOT NULL, mode TEXT NOT NULL, duration_s REAL NOT NULL,\n"
         "  accuracy REAL, efficiency REAL, stability REAL, failures INTEGER NOT NULL,\n"
         "  completed INTEGER NOT NULL, progress REAL, overall REAL,\n"
         "  settings TEXT NOT NULL DEFAULT '{}');\n";
}

const char* runTraceTableSql() {
  // The scores of a run along its path (every 0.5 m of progress, RunScorer), so two runs can be
  // compared where they were, not only how they ended. Scores in percent.
  return "CREATE TABLE run_trace(run_id INTEGER NOT NULL REFERENCES runs(id),\n"
         "  s_m REAL NOT NULL, t_s REAL NOT NULL, accuracy REAL, efficiency REAL,\n"
         "  stability REAL, overall REAL, failures INTEGER NOT NULL);\n"
         "CREATE INDEX run_trace_by_run ON run_trace(run_id);\n";
}

const std::vector<SchemaMigration>& schemaMigrations() {
  static const std::vector<SchemaMigration> steps = {
      {1, "the run history (table runs)", runsTableSql()},
      {2, "the score trace of every run (table run_trace)", runTraceTableSql()},
  };
  return steps;
}

void migrateLibrary(sqlite3* db, const std::string& path, int version) {
  if (version >= kLibrarySchemaVersion) return;
  if (version < 1)
    throw InputError(
        path, 0, "schema_version " + std::to_string(version) + " is not a version EBBA ever wrote");
  try {
    sqliteExec(db, "BEGIN IMMEDIATE", path);
    for (const SchemaMigration& m : schemaMigrations()) {
      if (m.from < version) continue;
      sqliteExec(db, m.sql, path);
    }
    SqliteStatement s(db, "UPDATE meta SET value = ? WHERE key = 'schema_version'", path);
    s.bind(1, std::to_string(kLibrarySchemaVersion)).run();
    sqliteExec(db, "COMMIT", path);
  } catch (const std::exception& e) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw InputError(path, 0,
                     "cannot upgrade the library from schema version " + std::to_string(version) +
                         " to " + std::to_string(kLibrarySchemaVersion) + ": " + e.what());
  }
}

}  // namespace ebba::adaptation
