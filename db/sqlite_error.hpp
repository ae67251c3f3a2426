// SQLite's errors as granstudy says them (db/database.cpp, db/statement.cpp):
// the message with the operating system's cause, and the throw of DbError or,
// for a lock held past the busy timeout, DbBusy. Internal to db/.
#pragma once

#include <sqlite3.h>

#include <cstring>
#include <string>

#include "db/database.hpp"

namespace granstudy::db {

// SQLite's message, and for a storage error the operating system's cause
// ("disk I/O error (File too large)", "database or disk is full (No space left on device)").
inline std::string error_text(sqlite3* db, const char* message = nullptr) {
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

[[noreturn]] inline void fail(sqlite3* db, const std::string& what) {
  const char* file = db ? sqlite3_db_filename(db, "main") : nullptr;
  if (db && (sqlite3_errcode(db) & 0xff) == SQLITE_BUSY)
    throw DbBusy((file && *file ? std::string(file) + ": " : std::string()) + what + ": " + error_text(db));
  throw DbError((file && *file ? std::string(file) + ": " : std::string()) + what + ": " + error_text(db));
}

}  // namespace granstudy::db
