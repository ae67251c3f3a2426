#include "db/database.hpp"

#include <nlohmann/json.hpp>

#include <sqlite3.h>

#include <chrono>
#include <ctime>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include <cstring>

#include "db/schema_sql.hpp"

namespace granstudy::db {

namespace {
// SQLite's message, and for a storage error the operating system's cause
// ("disk I/O error (File too large)", "database or disk is full (No space left on device)").
std::string error_text(sqlite3* db, const char* message = nullptr) {
  if (!db) return "out of memory";
  std::string msg = message ? message : sqlite3_errmsg(db);
  const int code = sqlite3_errcode(db) & 0xff;
  const int sys = sqlite3_system_errno(db);
  if (sys != 0 && (code == SQLITE_IOERR || code == SQLITE_FULL || code == SQLITE_CANTOPEN || code == SQLITE_READONLY))
    return msg + " (" + std::strerror(sys) + ")";
  // Without the system's cause (SQLite may have done other I/O since, as
  // the rollback after a failed commit), at least which operation failed.
  if (code == SQLITE_IOERR) {
    switch (sqlite3_extended_errcode(db)) {
      case SQLITE_IOERR_WRITE: return msg + " (a write to the file failed)";
      case SQLITE_IOERR_FSYNC: return msg + " (fsync failed)";
      case SQLITE_IOERR_TRUNCATE: return msg + " (truncating the file failed)";
      case SQLITE_IOERR_READ: return msg + " (a read failed)";
      case SQLITE_IOERR_SHORT_READ: return msg + " (the file is shorter than expected)";
      default: break;
    }
  }
  return msg;
}

[[noreturn]] void fail(sqlite3* db, const std::string& what) {
  const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
  throw DbError((file && *file ? std::string(file) + ": " : std::string()) + what + ": " + error_text(db));
}
}  // namespace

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

Database::Database(const std::string& path, OpenMode mode, Journal journal) : path_(path) {
  const int flags = mode == OpenMode::read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (mode == OpenMode::read_only && !std::filesystem::exists(path))
    throw DbError(path + ": no such database");
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_FULLMUTEX, nullptr) != SQLITE_OK) {
    std::string msg = path + ": cannot open database: " + (db_ ? sqlite3_errmsg(db_) : "out of memory");
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError(msg);
  }
  // A constructor that throws runs no destructor: close the connection here.
  try {
    configure(mode, journal);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

void Database::configure(OpenMode mode, Journal journal) {
  sqlite3_busy_timeout(db_, 30000);
  exec("PRAGMA foreign_keys = ON");
  if (mode == OpenMode::read_write) {
    // Switching the journal mode needs a moment of exclusive access; a second
    // process creating the same database at the same instant gets SQLITE_BUSY
    // without the busy handler, so retry for a while.
    const char* want = journal == Journal::wal ? "wal" : "delete";
    for (int attempt = 0;; ++attempt) {
      try {
        Stmt jm(db_, std::string("PRAGMA journal_mode = ") + want);
        if (jm.step() && jm.text(0) == want) break;
      } catch (const DbError&) {
        if (attempt > 300) throw;
      }
      if (attempt > 300) throw DbError(path_ + ": cannot switch the database to journal mode " + want);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    // NORMAL is safe with WAL; a rollback journal needs FULL to survive a crash of the node.
    exec(journal == Journal::wal ? "PRAGMA synchronous = NORMAL" : "PRAGMA synchronous = FULL");
    migrate();
  } else {
    Stmt v(db_, "PRAGMA user_version");
    v.step();
    const auto version = v.int64(0);
    if (version > kSchemaVersion)
      throw DbError(path_ + ": database schema version " + std::to_string(version) +
                    " is newer than this granstudy's (" + std::to_string(kSchemaVersion) + "); upgrade granstudy");
    if (version < 1) throw DbError(path_ + ": not a granstudy database (schema version 0)");
  }
}

Database::~Database() { sqlite3_close(db_); }

void Database::exec(std::string_view sql) {
  char* err = nullptr;
  const std::string s(sql);
  if (sqlite3_exec(db_, s.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = error_text(db_, err);
    sqlite3_free(err);
    throw DbError(path_ + ": " + msg + " (in: " + s.substr(0, 60) + ")");
  }
}

bool Database::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

std::int64_t Database::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
int Database::changes() const { return sqlite3_changes(db_); }

// A new database (version 0: an empty file) is created from db/schema.sql at
// the current version; an older one is migrated a version at a time:
// migrations[v] takes version v to v + 1 (db/migrations/).
void Database::migrate() {
  static constexpr const char* migrations[kSchemaVersion] = {nullptr, kMigration2Sql};
  // A migration rebuilds tables that others refer to: foreign keys are off
  // meanwhile (a no-op inside a transaction, so set here) and checked at the end.
  exec("PRAGMA foreign_keys = OFF");
  try {
    transaction([&] {
      std::int64_t version = 0, tables = 0;
      {
        // (Statements finished before any table is dropped: an open one locks it.)
        Stmt v(db_, "PRAGMA user_version");
        v.step();
        version = v.int64(0);
        Stmt t(db_, "SELECT count(*) FROM sqlite_master WHERE type = 'table'");
        t.step();
        tables = t.int64(0);
      }
      if (version > kSchemaVersion)
        throw DbError(path_ + ": database schema version " + std::to_string(version) +
                      " is newer than this granstudy's (" + std::to_string(kSchemaVersion) + "); upgrade granstudy");
      if (version == kSchemaVersion) return;
      if (version == 0) {
        // Refuse to take over a database that holds someone else's tables.
        if (tables > 0) throw DbError(path_ + ": not a granstudy database (it has tables but no schema version)");
        exec(kSchemaSql);
      } else {
        for (; version < kSchemaVersion; ++version) exec(migrations[version]);
        Stmt fk(db_, "PRAGMA foreign_key_check");
        if (fk.step()) throw DbError(path_ + ": migration left a broken reference in table " + fk.text(0));
      }
      exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
    });
  } catch (...) {
    exec("PRAGMA foreign_keys = ON");
    throw;
  }
  exec("PRAGMA foreign_keys = ON");
}

void check_database_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (fs::exists(p)) {
    if (fs::is_directory(p)) throw DbError(path + ": is a directory, not a database file");
    sqlite3* raw = nullptr;
    if (sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
      const std::string msg = raw ? sqlite3_errmsg(raw) : "out of memory";
      sqlite3_close(raw);
      throw DbError(path + ": cannot open database for writing: " + msg);
    }
    sqlite3_busy_timeout(raw, 30000);
    std::int64_t version = -1, tables = -1;
    {
      Stmt v(raw, "PRAGMA user_version");
      if (v.step()) version = v.int64(0);
      Stmt t(raw, "SELECT count(*) FROM sqlite_master WHERE type = 'table'");
      if (t.step()) tables = t.int64(0);
    }
    sqlite3_close(raw);
    if (version > kSchemaVersion)
      throw DbError(path + ": database schema version " + std::to_string(version) +
                    " is newer than this granstudy's (" + std::to_string(kSchemaVersion) + "); upgrade granstudy");
    // Version 0 with no tables is a database another process is just creating.
    if (version == 0 && tables > 0)
      throw DbError(path + ": not a granstudy database (it has tables but no schema version)");
    return;
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw DbError(path + ": directory " + dir.string() + " does not exist");
  const fs::path probe = dir / (".granstudy-probe-" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f) throw DbError(path + ": directory " + dir.string() + " is not writable");
  std::fclose(f);
  fs::remove(probe);
}

std::string now_iso8601() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double now_unix() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace granstudy::db
