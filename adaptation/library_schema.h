// The behavior library's schema versions and the migrations between them: a file written by an
// older EBBA is brought up to this program's version when it is opened, in one transaction, so
// no library ever becomes unreadable. To change the schema: bump kCurrentVersion, change the
// CREATE statements for new files (knowledge_base.cpp, schemaSql), and append the migration from
// the previous version here, with a test that opens a file of the previous version
// (test/adaptation/test_library_schema.cpp; see resources/libraries/README.md).
#pragma once

#include <string>
#include <vector>

struct sqlite3;

namespace ebba::adaptation {

struct SchemaMigration {
  int from = 0;           // the version it upgrades; the result is from + 1
  const char* what = "";  // one line for the log and the README
  const char* sql = "";   // run inside the migration's transaction
};

constexpr int kLibrarySchemaVersion = 3;

// Every migration, oldest first: migrations()[i].from == i + 1.
const std::vector<SchemaMigration>& schemaMigrations();

// Brings an open library file of `version` up to kLibrarySchemaVersion (one transaction; the
// stored schema_version is updated). InputError naming `path` if a step fails.
void migrateLibrary(sqlite3* db, const std::string& path, int version);

// The SQL of the tables the migrations added, for new files: kept here beside their migrations.
const char* runsTableSql();
// Version 3: the score trace of every run (table run_trace).
const char* runTraceTableSql();

}  // namespace ebba::adaptation
