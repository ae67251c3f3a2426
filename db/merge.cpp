#include "db/merge.hpp"
#include "db/store_internal.hpp"
#include "db/stored_values.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

#include "common/text.hpp"
#include "db/job_state.hpp"
#include "engine/checkpoint.hpp"

namespace granstudy::db {

namespace {

// Higher is further along: a job that ended (done, stalled or did not arrest:
// one job gives one outcome) beats a failed one beats one still to run.
int progress_rank(const std::string& text) {
  const std::optional<JobState> state = parse_job_state(text);
  if (state == JobState::done || state == JobState::stalled || state == JobState::did_not_arrest) return 3;
  if (state == JobState::failed) return 2;
  return 1;  // pending, running (a stale lease in a copied file)
}

// The tables of a job, besides its row in `jobs`: they travel together from
// the input that got furthest. (job_history is not compared between two
// inputs that both finished a job: it is the same for the same bits, and a
// job finished before schema 3 has none.)
constexpr const char* kJobTables[] = {"results", "distributions", "final_grains", "checkpoints", "job_history"};

// Columns of a table, in schema order, but those that are provenance, not science.
std::string science_columns(Database& db, const std::string& table) {
  Stmt st = db.prepare("SELECT name FROM pragma_table_info(?1)");
  st.bind(1, table);
  std::string cols;
  while (st.step()) {
    const std::string c = st.text(0);
    if (table == "results" && c == "wall_s") continue;
    cols += (cols.empty() ? "" : ", ") + c;
  }
  return cols;
}

// Rows of `table` for job ?1 that are in one schema and not the other
// (`also`: a further condition on the rows compared).
bool same_rows(Database& db, const std::string& table, const std::string& cols, const std::string& job_id,
               const std::string& also = "") {
  for (const auto& [a, b] : {std::pair{"main", "src"}, std::pair{"src", "main"}}) {
    Stmt st = db.prepare("SELECT count(*) FROM (SELECT " + cols + " FROM " + a + "." + table + " WHERE job_id = ?1" +
                         also + " EXCEPT SELECT " + cols + " FROM " + b + "." + table + " WHERE job_id = ?1" + also +
                         ")");
    st.bind(1, job_id);
    st.step();
    if (st.int64(0) != 0) return false;
  }
  return true;
}

// Whether job ?1 has its final state (final checkpoint) in `schema`: a
// results-only file (merge --results-only) has none.
bool has_state(Database& db, const char* schema, const std::string& job_id) {
  Stmt st = db.prepare(std::string("SELECT count(*) FROM ") + schema + ".checkpoints WHERE job_id = ?1 AND final = 1");
  st.bind(1, job_id);
  st.step();
  return st.int64(0) != 0;
}

// The final states of job ?1 in both files agree but for the wall time in them.
bool same_final_state(Database& db, const std::string& job_id, const std::string& out_name) {
  std::optional<std::string> blobs[2];
  const char* schemas[2] = {"main", "src"};
  for (int k = 0; k < 2; ++k) {
    Stmt st = db.prepare(std::string("SELECT step, blob FROM ") + schemas[k] +
                         ".checkpoints WHERE job_id = ?1 AND final = 1");
    st.bind(1, job_id);
    if (!st.step()) continue;
    try {
      blobs[k] = std::to_string(st.int64(0)) + ":" + checkpoint_state_bytes(st.blob(1));
    } catch (const CheckpointError& e) {
      throw MergeConflict("job " + job_id + ": its final state in " + (k == 0 ? out_name : std::string("the input")) +
                          " does not read: " + e.what());
    }
  }
  return blobs[0] == blobs[1];
}

// Copy the rows of `table` for job ?1 from src to main by column name, over
// the columns main has: two files of one schema version may order their
// columns differently (a migrated file has ALTER TABLE's columns at the end,
// a new one has them where schema.sql puts them), so `SELECT *` could put a
// value in the wrong column. A column the input lacks (a file of the first
// schema 3 has no incline columns) takes its default: the column's own, or
// for a parameter column of jobs the parameter's.
void copy_rows(Database& db, const std::string& table, const std::string& job_id, const std::string& extra_where = "") {
  std::vector<std::string> src_cols;
  {
    Stmt st = db.prepare("SELECT name FROM pragma_table_info(?1, 'src')");
    st.bind(1, table);
    while (st.step()) src_cols.push_back(st.text(0));
  }
  const nlohmann::json defaults = params_to_json(SimParams{});
  std::string cols, values;
  std::vector<nlohmann::json> literals;
  Stmt st = db.prepare("SELECT name, dflt_value FROM pragma_table_info(?1, 'main')");
  st.bind(1, table);
  while (st.step()) {
    const std::string c = st.text(0);
    const bool in_src = std::find(src_cols.begin(), src_cols.end(), c) != src_cols.end();
    if (!in_src && (!st.is_null(1) || table != "jobs" || !defaults.contains(c) || defaults[c].is_null())) continue;
    cols += (cols.empty() ? "" : ", ") + c;
    if (in_src) {
      values += (values.empty() ? "" : ", ") + c;
    } else {
      literals.push_back(defaults[c]);
      values += (values.empty() ? "" : ", ") + std::string("?") + std::to_string(literals.size() + 1);
    }
  }
  Stmt ins = db.prepare("INSERT INTO main." + table + " (" + cols + ") SELECT " + values + " FROM src." + table +
                        " WHERE job_id = ?1" + extra_where);
  ins.bind(1, job_id);
  for (std::size_t k = 0; k < literals.size(); ++k) {
    const auto& v = literals[k];
    const int i = static_cast<int>(k) + 2;
    if (v.is_boolean()) ins.bind(i, v.get<bool>() ? 1 : 0);
    else if (v.is_number_integer()) ins.bind(i, v.get<std::int64_t>());
    else if (v.is_number()) ins.bind(i, v.get<double>());
    else ins.bind(i, v.get<std::string>());
  }
  ins.run();
}

void copy_job_rows(Database& db, const std::string& job_id) {
  for (const char* t : kJobTables) {
    Stmt del = db.prepare(std::string("DELETE FROM main.") + t + " WHERE job_id = ?1");
    del.bind(1, job_id).run();
    copy_rows(db, t, job_id);
  }
}

// Distributions are compared on the kinds both files hold: a job measured
// before a kind existed (q6, since 2026-12-17) and the same job run again
// since are one job, the same bits (its results are compared whole).
constexpr const char* kCommonKinds =
    " AND kind IN (SELECT kind FROM main.distributions WHERE job_id = ?1 "
    "INTERSECT SELECT kind FROM src.distributions WHERE job_id = ?1)";

// The kinds only the input holds, added to main; returns whether there were any.
bool add_missing_kinds(Database& db, const std::string& job_id) {
  copy_rows(db, "distributions", job_id, " AND kind NOT IN (SELECT kind FROM main.distributions WHERE job_id = ?1)");
  return db.changes() > 0;  // (copy_rows is one INSERT ... SELECT)
}

// A job kept from main that has no history where the input has one (a job
// finished before schema 3 in main, again since): the input's history.
void copy_history_if_missing(Database& db, const std::string& job_id) {
  copy_rows(db, "job_history", job_id, " AND NOT EXISTS (SELECT 1 FROM main.job_history WHERE job_id = ?1)");
}

}  // namespace

int check_merge_input(const std::string& path) {
  Database in(path, OpenMode::read_only);  // refuses a missing file, schema 0 or a newer schema
  Stmt v = in.prepare("PRAGMA user_version");
  v.step();
  const int version = static_cast<int>(v.int64(0));
  Stmt ic = in.prepare("PRAGMA integrity_check");
  std::string report;
  while (ic.step()) report += (report.empty() ? "" : "; ") + ic.text(0);
  if (report != "ok") throw DbError(path + ": fails integrity_check: " + report.substr(0, 300));
  return version;
}

MergeStats merge_database(Database& out, const std::string& input_path, const std::string& out_name,
                          const std::string& input_name_arg) {
  const std::string& input_name = input_name_arg.empty() ? input_path : input_name_arg;
  MergeStats stats;
  {
    Stmt at = out.prepare("ATTACH DATABASE ?1 AS src");
    at.bind(1, input_path).run();
  }
  try {
    out.transaction([&] {
      // Studies by name: the input's title and spec when it ran the study later.
      out.exec(
          "INSERT INTO main.studies(name, title, spec_json, created_at, updated_at) "
          "SELECT name, title, spec_json, created_at, updated_at FROM src.studies WHERE true "
          "ON CONFLICT(name) DO UPDATE SET title = excluded.title, spec_json = excluded.spec_json, "
          "updated_at = excluded.updated_at WHERE excluded.updated_at > main.studies.updated_at");

      const std::string result_cols = science_columns(out, "results");
      const std::string dist_cols = science_columns(out, "distributions");
      const std::string grain_cols = science_columns(out, "final_grains");
      Stmt jobs = out.prepare("SELECT job_id, params_json, state FROM src.jobs ORDER BY job_id");
      Stmt mine = out.prepare("SELECT params_json, state FROM main.jobs WHERE job_id = ?1");
      Stmt step_of = out.prepare(
          "SELECT (SELECT coalesce(max(step), -1) FROM src.checkpoints WHERE job_id = ?1) > "
          "(SELECT coalesce(max(step), -1) FROM main.checkpoints WHERE job_id = ?1)");
      while (jobs.step()) {
        const std::string id = jobs.text(0), params = jobs.text(1), state = jobs.text(2);
        mine.reset();
        mine.bind(1, id);
        bool take = false;
        if (!mine.step()) {
          copy_rows(out, "jobs", id);
          take = true;
          ++stats.jobs_added;
        } else {
          // Compared as the engine reads them: a job written before a key
          // existed holds no such key, and takes its default.
          const auto canonical = [&](const std::string& text) { return canonical_params(text, id).dump(); };
          if (mine.text(0) != params && canonical(mine.text(0)) != canonical(params))
            throw MergeConflict("job " + id + ": different parameters in " + input_name + " and in " + out_name);
          const std::string have = mine.text(1);
          const int r_in = progress_rank(state), r_out = progress_rank(have);
          if (r_in > r_out) {
            take = true;
            ++stats.jobs_replaced;
          } else if (r_in == 3 && r_out == 3) {
            // The states are compared where both files hold them; a
            // results-only file (no states) is compared on its results.
            const bool state_in = has_state(out, "src", id), state_out = has_state(out, "main", id);
            const bool both_states = state_in && state_out;
            const bool same = same_rows(out, "results", result_cols, id) &&
                              same_rows(out, "distributions", dist_cols, id, kCommonKinds) &&
                              (!both_states || (same_rows(out, "final_grains", grain_cols, id) &&
                                                same_final_state(out, id, out_name)));
            if (!same)
              throw MergeConflict("job " + id + " is done in both " + input_name + " and " + out_name +
                                  " with different results");
            // The same job, and only the input holds its state: take it.
            take = state_in && !state_out;
            if (!take) {
              copy_history_if_missing(out, id);
              if (add_missing_kinds(out, id)) ++stats.jobs_completed;
            }
            ++(take ? stats.jobs_replaced : stats.jobs_same);
          } else if (r_in == r_out && r_in == 1) {
            // Both still to run: keep the checkpoint that got further.
            step_of.reset();
            step_of.bind(1, id);
            step_of.step();
            take = step_of.int64(0) != 0;
            ++(take ? stats.jobs_replaced : stats.jobs_same);
          } else {
            ++(r_in == r_out ? stats.jobs_same : stats.jobs_kept);
          }
          if (take) {
            Stmt up = out.prepare(
                "UPDATE main.jobs SET state = (SELECT state FROM src.jobs WHERE job_id = ?1), "
                "reason = (SELECT reason FROM src.jobs WHERE job_id = ?1) WHERE job_id = ?1");
            up.bind(1, id).run();
          }
        }
        if (take) {
          copy_job_rows(out, id);
          // No process owns a job of the merged file.
          Stmt free = out.prepare(
              "UPDATE main.jobs SET state = CASE state WHEN 'running' THEN 'pending' ELSE state END, "
              "claimed_by = NULL, lease_expires = NULL WHERE job_id = ?1");
          free.bind(1, id).run();
        }
      }
      // Study membership by study name.
      out.exec(
          "INSERT OR IGNORE INTO main.study_jobs(study_id, job_id) SELECT m.study_id, sj.job_id "
          "FROM src.study_jobs sj JOIN src.studies s ON s.study_id = sj.study_id "
          "JOIN main.studies m ON m.name = s.name");
      // A job that left a study in the input (its file no longer holds it) leaves it here too, and one
      // that came back is no longer listed as gone: a snapshot's membership is its source's.
      if (has_table(out, "study_jobs_left", "src")) {
        out.exec(
            "DELETE FROM main.study_jobs_left WHERE EXISTS (SELECT 1 FROM src.study_jobs sj "
            "JOIN src.studies s ON s.study_id = sj.study_id JOIN main.studies m ON m.name = s.name "
            "WHERE m.study_id = main.study_jobs_left.study_id AND sj.job_id = main.study_jobs_left.job_id)");
        out.exec(
            "INSERT OR REPLACE INTO main.study_jobs_left(study_id, job_id, left_at) SELECT m.study_id, l.job_id, l.left_at "
            "FROM src.study_jobs_left l JOIN src.studies s ON s.study_id = l.study_id "
            "JOIN main.studies m ON m.name = s.name WHERE l.job_id IN (SELECT job_id FROM main.jobs) AND NOT EXISTS "
            "(SELECT 1 FROM src.study_jobs sj WHERE sj.study_id = l.study_id AND sj.job_id = l.job_id)");
        out.exec(
            "DELETE FROM main.study_jobs WHERE EXISTS (SELECT 1 FROM main.study_jobs_left l "
            "WHERE l.study_id = main.study_jobs.study_id AND l.job_id = main.study_jobs.job_id)");
      }
      // Every attempt, once.
      Stmt runs = out.prepare(
          "INSERT INTO main.runs(job_id, status, reason, started_at, ended_at, start_step, steps, wall_s, "
          "particle_steps_per_s, host, granstudy_version, git_rev, compiler, build_type, arithmetic_revision, cpu_s) "
          "SELECT r.job_id, CASE r.status WHEN 'running' THEN 'interrupted' ELSE r.status END, r.reason, "
          "r.started_at, r.ended_at, r.start_step, r.steps, r.wall_s, r.particle_steps_per_s, r.host, "
          "r.granstudy_version, r.git_rev, r.compiler, r.build_type, r.arithmetic_revision, r.cpu_s FROM src.runs r "
          "WHERE NOT EXISTS ("
          "SELECT 1 FROM main.runs m WHERE m.job_id = r.job_id AND m.started_at = r.started_at AND "
          "m.host = r.host AND m.start_step = r.start_step AND m.steps IS r.steps AND m.ended_at IS r.ended_at) "
          "ORDER BY r.run_id");
      runs.run();
      stats.runs_added = static_cast<std::size_t>(out.changes());
    });
  } catch (...) {
    try {
      out.exec("DETACH DATABASE src");
    } catch (...) {
    }
    throw;
  }
  out.exec("DETACH DATABASE src");
  return stats;
}

namespace {
// The file a merge writes: `into` itself, or where a symbolic link `into`
// points (followed link by link), so that the merged file replaces the
// link's target and the link stays a link.
std::string merge_target(const std::string& into) {
  namespace fs = std::filesystem;
  fs::path p(into);
  for (int hops = 0; fs::is_symlink(p); ++hops) {
    if (hops > 40) throw DbError(into + ": too many levels of symbolic links");
    const fs::path t = fs::read_symlink(p);
    p = t.is_absolute() ? t : p.parent_path() / t;
  }
  return p.lexically_normal().string();
}
}  // namespace

MergeStats merge_files(const std::vector<std::string>& inputs, const std::string& into_arg, std::FILE* log,
                       const MergeOptions& opt) {
  namespace fs = std::filesystem;
  std::vector<int> versions;
  for (const auto& in : inputs) versions.push_back(check_merge_input(in));
  const std::string into = merge_target(into_arg);
  require_database_file(into);
  if (fs::exists(into)) {
    std::error_code ec;
    if (fs::exists(into + "-wal") && fs::file_size(into + "-wal", ec) > 0)
      throw DbError(into + " is open in another process (or was not closed cleanly: it has a -wal file); close "
                    "it, or open it once with `granstudy status --db " + into + "`");
    check_merge_input(into);
  }
  const std::string tmp = into + ".merging";
  // An input of an older schema is read from a migrated copy (the file itself
  // is left as it is); `into` is migrated in its copy, tmp, when opened.
  const auto input_copy = [&](std::size_t k) { return tmp + ".input" + std::to_string(k); };
  const auto remove_tmp = [&] {
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::remove(tmp + "-journal", ec);
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      fs::remove(input_copy(k), ec);
      fs::remove(input_copy(k) + "-journal", ec);
    }
  };
  remove_tmp();
  MergeStats total;
  try {
    if (fs::exists(into)) {
      Database src(into, OpenMode::read_only);
      Stmt v = src.prepare("VACUUM INTO ?1");
      v.bind(1, tmp).run();
    }
    {
      Database out(tmp, OpenMode::read_write, Journal::rollback);
      for (std::size_t k = 0; k < inputs.size(); ++k) {
        const std::string& in = inputs[k];
        std::string read_from = in;
        if (versions[k] < kSchemaVersion) {
          read_from = input_copy(k);
          {
            Database src(in, OpenMode::read_only);
            Stmt v = src.prepare("VACUUM INTO ?1");
            v.bind(1, read_from).run();
          }
          Database migrated(read_from, OpenMode::read_write, Journal::rollback);  // migrates the copy
        }
        const MergeStats s = merge_database(out, read_from, into, in);
        if (log)
          std::fprintf(log, "merged %s%s: %s new, %zu replaced, %zu identical, %zu kept, %s added\n", in.c_str(),
                       versions[k] < kSchemaVersion
                           ? (" (schema version " + std::to_string(versions[k]) + ", read from a migrated copy)").c_str()
                           : "",
                       common::count_of(s.jobs_added, "job").c_str(), s.jobs_replaced, s.jobs_same, s.jobs_kept,
                       common::count_of(s.runs_added, "run").c_str());
        if (log && s.jobs_completed > 0)
          std::fprintf(log, "  %s identical but for distribution kinds measured since (q6): taken from %s\n",
                       common::count_of(s.jobs_completed, "job").c_str(), in.c_str());
        if (read_from != in) {
          std::error_code ec;
          fs::remove(read_from, ec);
        }
        total.jobs_added += s.jobs_added;
        total.jobs_replaced += s.jobs_replaced;
        total.jobs_same += s.jobs_same;
        total.jobs_kept += s.jobs_kept;
        total.jobs_completed += s.jobs_completed;
        total.runs_added += s.runs_added;
      }
      if (opt.results_only) {
        // A job not ended that a study holds keeps its last checkpoint (a few
        // MB at most, one per job in flight): a partial study's file resumes
        // where it stopped. One of no study (it left an edited study, whose
        // new job went on from it) runs in no sweep: the file is no place for it.
        out.transaction([&] {
          out.exec("DELETE FROM final_grains");
          out.exec("DELETE FROM checkpoints WHERE final = 1 OR job_id NOT IN "
                   "(SELECT job_id FROM jobs WHERE state IN ('pending', 'running')) OR job_id NOT IN "
                   "(SELECT job_id FROM study_jobs)");
        });
        out.exec("VACUUM");
      }
      Stmt ic = out.prepare("PRAGMA integrity_check");
      ic.step();
      if (ic.text(0) != "ok") throw DbError(tmp + ": the merged file fails integrity_check: " + ic.text(0));
    }
    std::error_code ec;
    fs::remove(into + "-wal", ec);
    fs::remove(into + "-shm", ec);
    fs::rename(tmp, into);
  } catch (...) {
    remove_tmp();
    throw;
  }
  return total;
}

std::vector<std::string> jobs_not_ended(Database& db, const std::vector<std::string>& job_ids) {
  std::vector<std::string> out;
  Stmt st = db.prepare("SELECT state FROM jobs WHERE job_id = ?1");
  for (const auto& id : job_ids) {
    st.reset();
    st.bind(1, id);
    if (!st.step()) {
      out.push_back(id);
      continue;
    }
    const std::optional<JobState> state = parse_job_state(st.text(0));
    if (state != JobState::done && state != JobState::stalled && state != JobState::did_not_arrest) out.push_back(id);
  }
  return out;
}

}  // namespace granstudy::db
