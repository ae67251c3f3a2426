// The helpers db/store's files share (study_life.cpp, job_claims.cpp,
// job_results.cpp, job_queries.cpp): statements' bindings, the stored state,
// and the checks and writes that more than one stage of a job's life makes.
// Internal to db/: not part of the library's interface (db/store.hpp is).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/database.hpp"
#include "db/job_state.hpp"
#include "engine/thermo.hpp"

namespace granstudy::db {

// A table of a newer schema is absent from an older database opened read-only
// (`schema`: the attached database to look in, merge's "src"; our own names only).
inline bool has_table(Database& db, const std::string& name, const std::string& schema = "main") {
  Stmt st = db.prepare("SELECT count(*) FROM " + schema + ".sqlite_master WHERE type = 'table' AND name = ?1");
  st.bind(1, name);
  st.step();
  return st.int64(0) != 0;
}

// So is a column of a newer schema (an older database opened read-only is not migrated).
inline bool has_column(Database& db, const std::string& table, const std::string& column) {
  Stmt st = db.prepare("SELECT count(*) FROM pragma_table_info(?1) WHERE name = ?2");
  st.bind(1, table).bind(2, column);
  st.step();
  return st.int64(0) != 0;
}

// ?1 of a query over one study or all (NULL: every study).
inline void bind_study(Stmt& st, const std::optional<std::string>& study) {
  if (study) st.bind(1, *study);
  else st.bind_null(1);
}

// A state as stored: the schema's CHECK admits only JobState's names.
inline JobState stored_state(const std::string& text) {
  if (const auto s = parse_job_state(text)) return *s;
  throw DbError("a job in state '" + text + "', which this version does not know");
}

inline void bind_json(Stmt& st, int i, const nlohmann::json& v) {
  if (v.is_null()) st.bind_null(i);
  else if (v.is_boolean()) st.bind(i, static_cast<std::int64_t>(v.get<bool>()));
  else if (v.is_number_integer()) st.bind(i, v.get<std::int64_t>());
  else if (v.is_number()) st.bind(i, v.get<double>());
  else if (v.is_string()) st.bind(i, v.get<std::string>());
  else st.bind(i, v.dump());
}

// Inside a transaction: does `owner` still hold the job? Every write that
// advances or finishes a job asks first, so that a process that lost its
// lease (stopped, then another took the job over) writes nothing.
inline bool holds_claim(Database& db, const std::string& job_id, const std::string& owner) {
  Stmt who = db.prepare("SELECT claimed_by FROM jobs WHERE job_id = ?1 AND state = 'running'");
  who.bind(1, job_id);
  return who.step() && !who.is_null(0) && who.text(0) == owner;
}

inline void insert_history(Database& db, const std::string& job_id, const std::vector<Thermo>& rows) {
  Stmt st = db.prepare(
      "INSERT OR REPLACE INTO job_history(job_id, step, time, ke_per_grain, rotational_share, contacts_per_grain, "
      "neighbor_builds) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  for (const Thermo& t : rows) {
    st.reset();
    st.bind(1, job_id).bind(2, t.step).bind(3, t.time).bind(4, t.ke_per_grain).bind(5, t.rotational_share);
    st.bind(6, t.contacts_per_grain).bind(7, t.neighbor_builds).run();
  }
}

inline void clear_progress(Database& db, const std::string& job_id) {
  Stmt st = db.prepare("DELETE FROM job_progress WHERE job_id = ?1");
  st.bind(1, job_id).run();
}

}  // namespace granstudy::db
