// SqliteStatement: a prepared SQLite statement that is reused (reset, rebind) and finalized by
// RAII; errors throw std::runtime_error naming the database file and SQLite's message.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <string>

namespace ebba::adaptation {

// Runs SQL without results (schema, pragmas, BEGIN/COMMIT); throws on error.
void sqliteExec(sqlite3* db, const std::string& sql, const std::string& file);
[[noreturn]] void sqliteFail(sqlite3* db, const std::string& file, const std::string& what);

class SqliteStatement {
 public:
  SqliteStatement() = default;
  SqliteStatement(sqlite3* db, const std::string& sql, const std::string& file);
  SqliteStatement(SqliteStatement&& o) noexcept;
  SqliteStatement& operator=(SqliteStatement&& o) noexcept;
  SqliteStatement(const SqliteStatement&) = delete;
  SqliteStatement& operator=(const SqliteStatement&) = delete;
  ~SqliteStatement();

  // Bind parameters are 1-based, as in SQLite. A NaN double binds NULL.
  SqliteStatement& bind(int i, double v);
  SqliteStatement& bind(int i, std::int64_t v);
  SqliteStatement& bind(int i, const std::string& v);
  // True while a row is available; false when done.
  bool step();
  // Steps a statement that returns no rows.
  void run();
  // Ready for the next use (keeps the compiled statement).
  void reset();

  bool isNull(int col) const;
  double getDouble(int col) const;  // NULL reads as NaN
  std::int64_t getInt(int col) const;
  std::string getText(int col) const;

 private:
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
  std::string file_;
};

}  // namespace ebba::adaptation
