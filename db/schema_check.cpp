#include "db/schema_check.hpp"

#include <sqlite3.h>

#include <cctype>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "db/database.hpp"
#include "db/schema_sql.hpp"

namespace granstudy::db {

namespace {

// Blanks collapsed, the final ';' dropped: the text SQLite keeps of a CREATE
// is the statement as it was run.
std::string normalized(const std::string& sql) {
  std::string out;
  bool blank = false;
  for (char c : sql) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      blank = !out.empty();
      continue;
    }
    if (blank) out += ' ';
    blank = false;
    out += c;
  }
  while (!out.empty() && (out.back() == ';' || out.back() == ' ')) out.pop_back();
  return out;
}

struct KnownSchema {
  std::set<std::string> tables, indexes;
  std::set<std::string> views;  // normalized CREATE VIEW texts
};

// Every object the schema and the migrations create, by kind.
KnownSchema known_schema() {
  KnownSchema k;
  const std::regex create(R"(CREATE\s+(UNIQUE\s+)?(TABLE|INDEX|VIEW|TRIGGER)\s+(IF\s+NOT\s+EXISTS\s+)?(\w+))",
                          std::regex::icase);
  for (const char* text : {kSchemaSql, kMigration2Sql, kMigration3Sql, kMigration4Sql, kMigration5Sql}) {
    const std::string sql(text);
    for (auto it = std::sregex_iterator(sql.begin(), sql.end(), create); it != std::sregex_iterator(); ++it) {
      std::string kind = (*it)[2].str();
      for (char& c : kind) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      const std::string name = (*it)[4].str();
      if (kind == "TABLE") k.tables.insert(name);
      if (kind == "INDEX") k.indexes.insert(name);
      if (kind == "VIEW") {
        const auto end = sql.find(';', static_cast<std::size_t>(it->position(0)));
        const std::string view = normalized(sql.substr(static_cast<std::size_t>(it->position(0)),
                                                       end - static_cast<std::size_t>(it->position(0))));
        k.views.insert(view);
        // The first schema 3 (db/database.cpp repair_first_schema_3) wrote the
        // view before the incline columns existed; a write-open replaces it.
        const std::string incline = " j.tilt, j.flow_tilt, j.flow_time,";
        if (const auto at = view.find(incline); at != std::string::npos) {
          std::string first = view;
          k.views.insert(first.erase(at, incline.size()));
        }
      }
    }
  }
  return k;
}

}  // namespace

void check_schema_objects(sqlite3* db, const std::string& path) {
  const KnownSchema known = known_schema();
  sqlite3_stmt* st = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT type, name, sql FROM sqlite_master ORDER BY rowid", -1, &st, nullptr) != SQLITE_OK)
    throw DbError(path + ": cannot read its schema: " + sqlite3_errmsg(db));
  std::string refused;
  while (sqlite3_step(st) == SQLITE_ROW) {
    const auto col = [&](int c) {
      const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(st, c));
      return t ? std::string(t) : std::string();
    };
    const std::string type = col(0), name = col(1), sql = col(2);
    if (name.rfind("sqlite_", 0) == 0) continue;  // SQLite's own (autoindexes, sqlite_sequence, sqlite_stat1)
    bool ok = false;
    if (type == "table") ok = known.tables.count(name) > 0;
    else if (type == "index") ok = known.indexes.count(name) > 0;
    else if (type == "view") ok = known.views.count(normalized(sql)) > 0;
    if (!ok) {
      refused = type + " '" + name + "'";
      if (type == "view" && name == "study_results") refused += " (its text is not the one granstudy writes)";
      break;
    }
  }
  sqlite3_finalize(st);
  if (!refused.empty())
    throw DbError(path + ": " + refused +
                  " is not part of the schema granstudy writes: the file is refused before any of its statements "
                  "runs (a database from elsewhere may hold a trigger or a view that runs on its own; copy the "
                  "results you trust into a new database with `granstudy merge`)");
}

}  // namespace granstudy::db
