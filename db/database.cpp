#include "db/database.hpp"

#include "db/schema_check.hpp"

#include <nlohmann/json.hpp>

#include <sqlite3.h>

#include <chrono>
#include <ctime>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <cstring>

#include "common/files.hpp"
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
  if (db && (sqlite3_errcode(db) & 0xff) == SQLITE_BUSY)
    throw DbBusy((file && *file ? std::string(file) + ": " : std::string()) + what + ": " + error_text(db));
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

namespace {

// The file format's read version (header byte 18): 1 a rollback journal, 2 WAL;
// 0 when the file is too short to say (empty: a database being created).
int header_read_version(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return 0;
  unsigned char header[100] = {};
  const std::size_t n = std::fread(header, 1, sizeof header, f);
  std::fclose(f);
  return n == sizeof header && std::memcmp(header, "SQLite format 3", 16) == 0 ? header[18] : 0;
}

bool directory_writable(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path dir = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  return ::access(dir.c_str(), W_OK) == 0;
}

// A file: URI for a path (RFC 3986 percent-encoding of what a URI may not hold).
std::string file_uri(const std::string& path) {
  std::string uri = "file:";
  const std::string abs = std::filesystem::absolute(path).string();
  for (const unsigned char c : abs) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') uri += static_cast<char>(c);
    else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    }
  }
  return uri;
}

// Copy the whole database at `path` into a new in-memory database, under one
// short read lock (SQLite's online backup). A writer waits for that lock only
// while the pages are copied, never for the reader's queries.
sqlite3* snapshot_into_memory(const std::string& path) {
  sqlite3* src = nullptr;
  if (sqlite3_open_v2(path.c_str(), &src, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = path + ": cannot open database: " + (src ? sqlite3_errmsg(src) : "out of memory");
    sqlite3_close(src);
    throw DbError(msg);
  }
  sqlite3* mem = nullptr;
  if (sqlite3_open_v2(":memory:", &mem, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(mem);
    sqlite3_close(src);
    throw DbError(path + ": cannot open an in-memory copy: out of memory");
  }
  sqlite3_backup* b = sqlite3_backup_init(mem, "main", src, "main");
  int rc = SQLITE_OK;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  if (b) {
    while (true) {
      rc = sqlite3_backup_step(b, -1);
      if (rc == SQLITE_DONE) break;
      if ((rc == SQLITE_BUSY || rc == SQLITE_LOCKED) && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        continue;
      }
      break;
    }
    sqlite3_backup_finish(b);
  }
  const std::string why = !b ? sqlite3_errmsg(mem) : sqlite3_errstr(rc);
  const int src_code = sqlite3_extended_errcode(src);
  sqlite3_close(src);
  if (!b || rc != SQLITE_DONE) {
    sqlite3_close(mem);
    if (rc == SQLITE_BUSY || rc == SQLITE_LOCKED)
      throw DbBusy(path + ": database is busy: another process held a write lock on it for 30 s; try again");
    if (src_code == SQLITE_READONLY_ROLLBACK || src_code == SQLITE_CANTOPEN)
      throw DbError(path + ": has a hot journal (a writer stopped mid-transaction): `granstudy run` on it rolls "
                           "that back; it cannot be read until then");
    throw DbError(path + ": cannot read database: " + why);
  }
  return mem;
}

}  // namespace

Database::Database(const std::string& path, OpenMode mode, Journal journal) : path_(path) {
  require_database_file(path);
  if (mode == OpenMode::read_only) {
    if (!std::filesystem::exists(path)) throw DbError(path + ": no such database");
    // Readers never hold a lock a writer waits on. WAL readers do not block
    // the writer; a rollback-journal file (a shard) is read from a snapshot
    // taken under one short read lock. A WAL file in a directory this process
    // cannot write (no -shm can be made there) is opened immutable: nothing
    // can be writing it there.
    const bool wal = header_read_version(path) == 2;
    if (!wal) {
      db_ = snapshot_into_memory(path);
    } else {
      const bool immutable = !directory_writable(path);
      const std::string name = immutable ? file_uri(path) + "?immutable=1" : path;
      const int flags = SQLITE_OPEN_READONLY | SQLITE_OPEN_FULLMUTEX | (immutable ? SQLITE_OPEN_URI : 0);
      if (sqlite3_open_v2(name.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
        std::string msg = path + ": cannot open database: " + (db_ ? sqlite3_errmsg(db_) : "out of memory");
        sqlite3_close(db_);
        db_ = nullptr;
        throw DbError(msg);
      }
    }
  } else if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                             nullptr) != SQLITE_OK) {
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
  check_schema_objects(db_, path_);  // before any of the file's own statements can run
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
    if ((sqlite3_errcode(db_) & 0xff) == SQLITE_BUSY)
      throw DbBusy(path_ + ": " + msg + " (in: " + s.substr(0, 60) + ")");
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
  static constexpr const char* migrations[kSchemaVersion] = {nullptr, kMigration2Sql, kMigration3Sql, kMigration4Sql,
                                                                          kMigration5Sql};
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
        for (; version < kSchemaVersion; ++version) {
          if (version == 3) repair_first_schema_3();
          exec(migrations[version]);
        }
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

// Schema 3 as first written (2026-12-17, before the flow-arrest keys) had no
// tilt, flow_tilt, flow_time columns, and its study_results view none either;
// files written then say user_version 3 all the same. Give them the columns
// (jobs of that time ran without an incline: the defaults) and today's view.
void Database::repair_first_schema_3() {
  {
    Stmt has(db_, "SELECT count(*) FROM pragma_table_info('jobs') WHERE name = 'tilt'");
    has.step();
    if (has.int64(0) != 0) return;
  }
  const std::string m3 = kMigration3Sql;
  const auto view = m3.find("CREATE VIEW study_results");
  const auto end = m3.find(";", view);
  if (view == std::string::npos || end == std::string::npos) throw DbError("migration 3 has no study_results view");
  exec("ALTER TABLE jobs ADD COLUMN tilt REAL NOT NULL DEFAULT 0; "
       "ALTER TABLE jobs ADD COLUMN flow_tilt REAL NOT NULL DEFAULT 0; "
       "ALTER TABLE jobs ADD COLUMN flow_time REAL NOT NULL DEFAULT 0; "
       "DROP VIEW IF EXISTS study_results;");
  exec(m3.substr(view, end - view + 1));
}

void require_database_file(const std::string& path) {
  // A FIFO would block the open forever; a directory or a device is no database.
  if (const std::string kind = common::not_regular_file_kind(path); !kind.empty())
    throw DbError(path + ": is " + kind + ", not a database file");
}

void check_database_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (fs::exists(p)) {
    require_database_file(path);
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

namespace {

// The authorizer of prepare_read_only_query (SQLite's sqlite3_set_authorizer):
// reads only. Any action not listed is denied.
int read_only_authorizer(void* refused, int action, const char* a1, const char* a2, const char*, const char*) {
  auto deny = [&](const std::string& what) {
    auto* why = static_cast<std::string*>(refused);
    if (why->empty()) *why = what;
    return SQLITE_DENY;
  };
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE: return SQLITE_OK;
    case SQLITE_FUNCTION: {
      const std::string f = a2 ? a2 : "";
      for (const char* touches_files : {"load_extension", "readfile", "writefile", "edit", "fts3_tokenizer"})
        if (f == touches_files) return deny("the function " + f + "() touches files");
      return SQLITE_OK;
    }
    case SQLITE_PRAGMA: {
      const std::string name = a1 ? a1 : "";
      for (const char* reads : {"table_info", "table_xinfo", "index_list", "index_info", "index_xinfo",
                                "foreign_key_list", "foreign_key_check", "integrity_check", "quick_check",
                                "collation_list", "function_list", "pragma_list", "database_list", "page_count",
                                "compile_options"})
        if (name == reads) return SQLITE_OK;
      if ((name == "user_version" || name == "schema_version" || name == "application_id") && !a2) return SQLITE_OK;
      return deny("PRAGMA " + name + (a2 ? " = " + std::string(a2) : std::string()) + " is not a read-only pragma");
    }
    case SQLITE_ATTACH: return deny("ATTACH (and VACUUM INTO, which attaches its output) writes files");
    case SQLITE_TRANSACTION: return deny("a transaction statement");
    case SQLITE_INSERT: return deny(std::string("INSERT into ") + (a1 ? a1 : "?"));
    case SQLITE_UPDATE:
      // A table-valued pragma (pragma_table_info('t')) connects its eponymous
      // virtual table, which SQLite authorizes as an update of sqlite_master;
      // no statement can write the schema table itself (writable_schema is a
      // pragma refused above, and the connection is read-only).
      if (a1 && std::string(a1) == "sqlite_master") return SQLITE_OK;
      return deny(std::string("UPDATE of ") + (a1 ? a1 : "?"));
    case SQLITE_DELETE: return deny(std::string("DELETE from ") + (a1 ? a1 : "?"));
    default: return deny("a statement that changes the database (authorizer action " + std::to_string(action) + ")");
  }
}

}  // namespace

Stmt prepare_read_only_query(Database& db, const std::string& sql) {
  sqlite3* h = db.handle();
  std::string refused;
  sqlite3_set_authorizer(h, read_only_authorizer, &refused);
  struct Uninstall {
    sqlite3* h;
    ~Uninstall() { sqlite3_set_authorizer(h, nullptr, nullptr); }
  } uninstall{h};
  // Exactly one statement: what follows the first must be blanks or comments.
  const char* tail = nullptr;
  sqlite3_stmt* first = nullptr;
  const int rc = sqlite3_prepare_v2(h, sql.c_str(), static_cast<int>(sql.size()), &first, &tail);
  if (rc != SQLITE_OK) {
    const std::string msg = sqlite3_errmsg(h);
    sqlite3_finalize(first);
    if (!refused.empty()) throw DbError("query refused: " + refused + "; `granstudy query` only reads");
    throw DbError("SQL error: " + msg);
  }
  if (!first) throw DbError("query: no SQL statement given");
  const bool reads_only = sqlite3_stmt_readonly(first) != 0;
  sqlite3_finalize(first);
  if (!reads_only) throw DbError("query refused: the statement would write; `granstudy query` only reads");
  if (tail && *tail) {
    sqlite3_stmt* second = nullptr;
    const char* rest = nullptr;
    const int rc2 = sqlite3_prepare_v2(h, tail, -1, &second, &rest);
    sqlite3_finalize(second);
    if (rc2 != SQLITE_OK || second)
      throw DbError("query takes one SQL statement; another follows the first: '" +
                    std::string(tail).substr(0, 60) + "'");
  }
  refused.clear();
  // Prepared again through Stmt (its errors and lifetime), the authorizer
  // still installed.
  return db.prepare(std::string_view(sql.c_str(), static_cast<std::size_t>(tail - sql.c_str())));
}

Journal journal_of(const std::string& path) {
  Database d(path, OpenMode::read_only);
  Stmt st = d.prepare("PRAGMA journal_mode");
  st.step();
  return st.text(0) == "wal" ? Journal::wal : Journal::rollback;
}

std::string default_db_path() {
  if (const char* env = std::getenv("GRANSTUDY_DB"); env && *env) return env;
  return "granstudy.db";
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
