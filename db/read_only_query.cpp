// `granstudy query`: a user's SQL run read-only (db/database.hpp
// prepare_read_only_query): one statement, refused by SQLite's authorizer if it
// would write, attach, load an extension or set a pragma that writes.
#include "db/database.hpp"
#include "db/sqlite_error.hpp"

#include <sqlite3.h>

#include <cstring>
#include <string>

namespace granstudy::db {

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


}  // namespace granstudy::db
