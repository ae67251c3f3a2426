// A thin RAII layer over the SQLite C API, plus opening and migrating a
// granstudy database. Everything that writes SQL text lives in db/.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace granstudy::db {

inline constexpr int kSchemaVersion = 6;

struct DbError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Another process held a lock on the database past the busy timeout (30 s):
// the storage is sound, the file was busy.
struct DbBusy : DbError {
  using DbError::DbError;
};

class Stmt {
 public:
  Stmt(sqlite3* db, std::string_view sql);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  Stmt& bind(int i, std::int64_t v);
  Stmt& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  Stmt& bind(int i, double v);
  Stmt& bind(int i, const std::string& v);
  Stmt& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Stmt& bind_blob(int i, std::string_view bytes);
  Stmt& bind_null(int i);
  // Bind a named parameter (":name") if the statement has it.
  Stmt& bind_named(const char* name, const std::string& v);
  Stmt& bind_optional(int i, std::optional<double> v) { return v ? bind(i, *v) : bind_null(i); }

  bool step();  // true while a row is available
  void run();   // step to completion
  void reset();

  int columns() const;
  bool is_null(int c) const;
  std::int64_t int64(int c) const;
  double real(int c) const;
  std::string text(int c) const;
  std::string blob(int c) const;
  enum class ColumnType { null, integer, real, text, blob };
  ColumnType column_type(int c) const;
  // A cell as text: "" for NULL, the shortest text that reads back to the
  // same double for a REAL, "<blob N bytes>" for a BLOB (query output, CSVs).
  std::string cell_text(int c) const;
  std::string name(int c) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* st_ = nullptr;
};

enum class OpenMode { read_write, read_only };

// How a read-write database keeps its journal. WAL (the default) lets readers
// run beside the writer on one host; its shared-memory index does not work
// across hosts on a network filesystem, so a file that a cluster task writes
// there (a shard of a Slurm array) uses a rollback journal (SQLite's "WAL" and
// "SQLite over a network" pages).
enum class Journal { wal, rollback };

class Database {
 public:
  // Opens (creating if needed, for read_write) and migrates to kSchemaVersion.
  // A database of a newer schema version is refused.
  Database(const std::string& path, OpenMode mode, Journal journal = Journal::wal);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(std::string_view sql);
  Stmt prepare(std::string_view sql) { return Stmt(db_, sql); }
  sqlite3* handle() { return db_; }
  const std::string& path() const { return path_; }
  std::int64_t last_insert_rowid() const;
  int changes() const;

  // BEGIN IMMEDIATE ... COMMIT, rolled back if fn throws. A full disk or an
  // I/O error may have rolled the transaction back already (SQLite does so
  // for SQLITE_FULL, SQLITE_IOERR): then there is nothing to roll back, and
  // the error that says why is the one that propagates.
  template <class F>
  void transaction(F&& fn) {
    exec("BEGIN IMMEDIATE");
    try {
      fn();
      exec("COMMIT");
    } catch (...) {
      if (in_transaction()) {
        try {
          exec("ROLLBACK");
        } catch (...) {
        }
      }
      throw;
    }
  }
  bool in_transaction() const;

 private:
  void configure(OpenMode mode, Journal journal);
  void migrate();
  void repair_first_schema_3();
  sqlite3* db_ = nullptr;
  std::string path_;
};

// A user's SQL for `granstudy query`: exactly one statement, and one that only
// reads (an SQLite authorizer allows SELECT, reads of tables, functions that
// touch no file, recursive CTEs and the read-only pragmas such as table_info
// and integrity_check; no ATTACH, hence no VACUUM INTO, no writes, no
// transactions). Throws DbError saying what was refused.
Stmt prepare_read_only_query(Database& db, const std::string& sql);

// Throws DbError "<path>: is a FIFO, not a database file" unless path is a
// regular file (after symlinks) or absent.
void require_database_file(const std::string& path);

// Check before anything runs: the database path can be created or opened for
// writing, and is not of a newer schema. Throws DbError naming the path.
void check_database_path(const std::string& path);

std::string now_iso8601();

// The journal an existing database file has (a shard file's rollback
// journal, else WAL), so that a command that writes to it keeps it.
Journal journal_of(const std::string& path);

// The database a command uses without --db: $GRANSTUDY_DB, else ./granstudy.db.
std::string default_db_path();
double now_unix();

}  // namespace granstudy::db
