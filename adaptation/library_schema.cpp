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

const std::vector<SchemaMigration>& schemaMigrations() {
  static const std::vector<SchemaMigration> steps = {
      {1, "the run history (table runs)", runsTableSql()},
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
