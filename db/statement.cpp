// A prepared statement (db/database.hpp Stmt): binding, stepping, reading columns.
#include "db/database.hpp"
#include "db/sqlite_error.hpp"

#include <sqlite3.h>

#include <string>

#include <nlohmann/json.hpp>

namespace granstudy::db {

Stmt::Stmt(sqlite3* db, std::string_view sql) : db_(db) {
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &st_, nullptr) != SQLITE_OK)
    fail(db, "SQL error in '" + std::string(sql.substr(0, 80)) + "'");
}
Stmt::~Stmt() { sqlite3_finalize(st_); }

Stmt& Stmt::bind(int i, std::int64_t v) {
  if (sqlite3_bind_int64(st_, i, v) != SQLITE_OK) fail(db_, "bind");
  return *this;
}
Stmt& Stmt::bind(int i, double v) {
  if (sqlite3_bind_double(st_, i, v) != SQLITE_OK) fail(db_, "bind");
  return *this;
}
Stmt& Stmt::bind(int i, const std::string& v) {
  if (sqlite3_bind_text(st_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_, "bind");
  return *this;
}
Stmt& Stmt::bind_blob(int i, std::string_view bytes) {
  if (sqlite3_bind_blob64(st_, i, bytes.data(), bytes.size(), SQLITE_TRANSIENT) != SQLITE_OK) fail(db_, "bind");
  return *this;
}
Stmt& Stmt::bind_null(int i) {
  if (sqlite3_bind_null(st_, i) != SQLITE_OK) fail(db_, "bind");
  return *this;
}

Stmt& Stmt::bind_named(const char* name, const std::string& v) {
  const int i = sqlite3_bind_parameter_index(st_, name);
  return i > 0 ? bind(i, v) : *this;
}

bool Stmt::step() {
  const int rc = sqlite3_step(st_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, "SQL step");
}
void Stmt::run() {
  while (step()) {
  }
}
void Stmt::reset() {
  sqlite3_reset(st_);
  sqlite3_clear_bindings(st_);
}
int Stmt::columns() const { return sqlite3_column_count(st_); }
bool Stmt::is_null(int c) const { return sqlite3_column_type(st_, c) == SQLITE_NULL; }
std::int64_t Stmt::int64(int c) const { return sqlite3_column_int64(st_, c); }
double Stmt::real(int c) const { return sqlite3_column_double(st_, c); }
std::string Stmt::text(int c) const {
  const auto* p = sqlite3_column_text(st_, c);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(st_, c)))
           : std::string();
}
std::string Stmt::blob(int c) const {
  const void* p = sqlite3_column_blob(st_, c);
  return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(st_, c)))
           : std::string();
}
Stmt::ColumnType Stmt::column_type(int c) const {
  switch (sqlite3_column_type(st_, c)) {
    case SQLITE_NULL: return ColumnType::null;
    case SQLITE_INTEGER: return ColumnType::integer;
    case SQLITE_FLOAT: return ColumnType::real;
    case SQLITE_BLOB: return ColumnType::blob;
    default: return ColumnType::text;
  }
}

std::string Stmt::cell_text(int c) const {
  switch (column_type(c)) {
    case ColumnType::null: return "";
    case ColumnType::integer: return std::to_string(int64(c));
    case ColumnType::real: return nlohmann::json(real(c)).dump();
    case ColumnType::blob: return "<blob " + std::to_string(blob(c).size()) + " bytes>";
    case ColumnType::text: break;
  }
  return text(c);
}
std::string Stmt::name(int c) const { return sqlite3_column_name(st_, c); }

}  // namespace granstudy::db
