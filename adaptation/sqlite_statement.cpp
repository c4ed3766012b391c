#include "adaptation/sqlite_statement.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/input_error.h"

namespace ebba::adaptation {

void sqliteFail(sqlite3* db, const std::string& file, const std::string& what) {
  throw std::runtime_error(file + ": " + what + ": " + (db ? sqlite3_errmsg(db) : "no database"));
}

void sqliteExec(sqlite3* db, const std::string& sql, const std::string& file) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    throw std::runtime_error(file + ": " + msg + " (in: " + sql.substr(0, 60) + ")");
  }
}

SqliteStatement::SqliteStatement(sqlite3* db, const std::string& sql, const std::string& file)
    : db_(db), file_(file) {
  if (sqlite3_prepare_v3(db, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr) !=
      SQLITE_OK) {
    sqliteFail(db, file, "cannot prepare '" + sql.substr(0, 60) + "'");
  }
}

SqliteStatement::SqliteStatement(SqliteStatement&& o) noexcept
    : db_(o.db_), stmt_(std::exchange(o.stmt_, nullptr)), file_(std::move(o.file_)) {}

SqliteStatement& SqliteStatement::operator=(SqliteStatement&& o) noexcept {
  if (this != &o) {
    sqlite3_finalize(stmt_);
    db_ = o.db_;
    stmt_ = std::exchange(o.stmt_, nullptr);
    file_ = std::move(o.file_);
  }
  return *this;
}

SqliteStatement::~SqliteStatement() {
  sqlite3_finalize(stmt_);
}

SqliteStatement& SqliteStatement::bind(int i, double v) {
  const int rc = std::isnan(v) ? sqlite3_bind_null(stmt_, i) : sqlite3_bind_double(stmt_, i, v);
  if (rc != SQLITE_OK) sqliteFail(db_, file_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int i, std::int64_t v) {
  if (sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) sqliteFail(db_, file_, "bind");
  return *this;
}

SqliteStatement& SqliteStatement::bind(int i, const std::string& v) {
  if (sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) !=
      SQLITE_OK) {
    sqliteFail(db_, file_, "bind");
  }
  return *this;
}

bool SqliteStatement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  sqliteFail(db_, file_, "query failed");
}

void SqliteStatement::run() {
  while (step()) {
  }
}

void SqliteStatement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool SqliteStatement::isNull(int col) const {
  return sqlite3_column_type(stmt_, col) == SQLITE_NULL;
}

double SqliteStatement::getDouble(int col) const {
  const int type = sqlite3_column_type(stmt_, col);
  if (type == SQLITE_NULL) return std::numeric_limits<double>::quiet_NaN();
  if (type == SQLITE_TEXT || type == SQLITE_BLOB) {
    // sqlite3_column_double would read 'abc' (edited in by hand, or a damaged row) as 0.
    const char* name = sqlite3_column_name(stmt_, col);
    std::string text = type == SQLITE_TEXT ? getText(col) : std::string("<binary data>");
    if (text.size() > 40) text = text.substr(0, 40) + "...";
    throw InputError(file_, 0,
                     std::string("column '") + (name ? name : "?") + "' holds '" + text +
                         "', not a number (a library cell edited outside EBBA?)");
  }
  return sqlite3_column_double(stmt_, col);
}

std::int64_t SqliteStatement::getInt(int col) const {
  return sqlite3_column_int64(stmt_, col);
}

std::string SqliteStatement::getText(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}

}  // namespace ebba::adaptation
