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

#include "db/sqlite_error.hpp"

namespace granstudy::db {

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
  static constexpr const char* migrations[kSchemaVersion] = {nullptr,        kMigration2Sql, kMigration3Sql,
                                                                          kMigration4Sql, kMigration5Sql, kMigration6Sql};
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
