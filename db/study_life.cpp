// A study's life cycle in the database: registering it and its jobs (an edit's
// changes, a job that goes on with a larger budget), forgetting it, collecting
// the jobs of no study, the summaries, and the retries of ended jobs.
#include "db/store.hpp"
#include "common/names.hpp"
#include "db/store_internal.hpp"
#include "db/stored_values.hpp"


#include "common/text.hpp"
#include "engine/arithmetic.hpp"

#include "engine/params.hpp"
#include "engine/periodic.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace granstudy::db {

namespace {

// A job's parameters without its step budget, as JSON text: jobs that differ
// in max_steps alone are the same physics run for longer.
std::string without_budget(nlohmann::json params) {
  params.erase("max_steps");
  return params.dump();
}

// The jobs that ran out of steps (failed "not_converged") and kept their final
// state at a KE check, by their parameters without max_steps.
struct OutOfSteps {
  std::string job_id;
  std::int64_t max_steps = 0;
};
std::map<std::string, OutOfSteps> out_of_steps(Database& db) {
  std::map<std::string, OutOfSteps> out;
  Stmt st = db.prepare(
      "SELECT j.job_id, j.params_json, j.max_steps FROM jobs j JOIN checkpoints c USING (job_id) "
      "WHERE j.state = 'failed' AND j.reason LIKE 'not_converged:%' AND c.final = 1 AND c.step = j.max_steps "
      "AND c.step % j.ke_check_every = 0");
  while (st.step()) {
    const std::string key = without_budget(stored_params(st.text(1), st.text(0)));
    auto& o = out[key];
    if (st.int64(2) > o.max_steps) o = {st.text(0), st.int64(2)};
  }
  return out;
}

// A job's parameters without its stall_time, as JSON text: jobs that differ in
// it alone are the same run, watched for longer (the rule ends a job and
// changes nothing of one it does not end: docs/model.md "Stopping").
std::string without_stall_time(nlohmann::json params) {
  params.erase("stall_time");
  return params.dump();
}

// The jobs that stalled, with their final state (kept at the KE check that
// ended them), by their parameters without stall_time; of several, the one
// watched longest.
struct StalledJob {
  std::string job_id;
  double stall_time = 0;
  std::int64_t step = 0;
};
std::map<std::string, StalledJob> stalled_jobs(Database& db) {
  std::map<std::string, StalledJob> out;
  Stmt st = db.prepare(
      "SELECT j.job_id, j.params_json, c.step FROM jobs j JOIN checkpoints c USING (job_id) "
      "WHERE j.state = 'stalled' AND c.final = 1 AND c.step % j.ke_check_every = 0");
  while (st.step()) {
    const nlohmann::json params = stored_params(st.text(1), st.text(0));
    const double watched = params.value("stall_time", 100.0);
    auto [it, fresh] = out.try_emplace(without_stall_time(params));
    if (fresh || watched > it->second.stall_time) it->second = {st.text(0), watched, st.int64(2)};
  }
  return out;
}

// A job's parameters without what only ends a run (its step budget and its
// stall rule), as JSON text: a run under one of them is, up to where it
// ended, the same run under any other (docs/model.md "Stopping").
std::string without_endings(nlohmann::json params) {
  params.erase("max_steps");
  params.erase("stall_time");
  return params.dump();
}

// Whether a stall rule of `later` watches for at least as long as one of
// `earlier` (0: the rule off, which watches for ever).
bool watches_at_least(double later, double earlier) { return later == 0 || (earlier > 0 && later >= earlier); }

// An earlier job that a new one is up to a step: done (the same run, under a
// longer stall rule or a budget it did not need; `steps` its last step) or
// paused (a checkpoint at `steps` of a job still to finish).
struct Twin {
  std::string job_id;
  double stall_time = 0;
  std::int64_t steps = 0;
};
std::multimap<std::string, Twin> twins(Database& db, const char* sql) {
  std::multimap<std::string, Twin> out;
  Stmt st = db.prepare(sql);
  while (st.step()) {
    const nlohmann::json params = stored_params(st.text(1), st.text(0));
    out.emplace(without_endings(params), Twin{st.text(0), params.value("stall_time", 100.0), st.int64(2)});
  }
  return out;
}

// The earlier job a new one takes from, and the step: one done that a new
// job, watched at least as long and with a budget of at least its steps,
// repeats bit for bit (`done`: its record is the new job's); or one it goes
// on from: one that ran out of steps (the new job differs in a larger
// max_steps alone), one that stalled (it differs in a longer stall_time
// alone, or 0: the rule off), or one paused at a checkpoint under a shorter
// rule or another budget (an edited study's jobs in flight). The new job
// resumes from that job's state, with the bits of one uninterrupted run.
struct Earlier {
  std::string job_id;
  std::int64_t step = 0;
  bool done = false;
};
struct EarlierJobs {
  std::map<std::string, OutOfSteps> ran_out;
  std::map<std::string, StalledJob> stalled;
  std::multimap<std::string, Twin> done, paused;
  explicit EarlierJobs(Database& db)
      : ran_out(out_of_steps(db)),
        stalled(stalled_jobs(db)),
        done(twins(db, "SELECT j.job_id, j.params_json, r.steps FROM jobs j JOIN results r USING (job_id) "
                       "WHERE j.state = 'done' AND r.steps IS NOT NULL")),
        paused(twins(db, "SELECT j.job_id, j.params_json, c.step FROM jobs j JOIN checkpoints c USING (job_id) "
                         "WHERE j.state IN ('pending', 'running') AND c.final = 0 AND c.step > 0")) {}
  std::optional<Earlier> for_job(const nlohmann::json& params, const SimParams& p) const {
    const std::string key = without_endings(params);
    for (auto [it, end] = done.equal_range(key); it != end; ++it)
      if (watches_at_least(p.stall_time, it->second.stall_time) && it->second.steps <= p.max_steps)
        return Earlier{it->second.job_id, it->second.steps, true};
    std::optional<Earlier> best;
    const auto take = [&](const std::string& id, std::int64_t step) {
      if (!best || step > best->step) best = Earlier{id, step, false};
    };
    if (const auto it = ran_out.find(without_budget(params)); it != ran_out.end() && it->second.max_steps < p.max_steps)
      take(it->second.job_id, it->second.max_steps);
    if (const auto it = stalled.find(without_stall_time(params)); it != stalled.end()) {
      const StalledJob& e = it->second;
      const bool longer = e.stall_time > 0 && (p.stall_time == 0 || p.stall_time > e.stall_time);
      if (longer && e.step < p.max_steps) take(e.job_id, e.step);
    }
    for (auto [it, end] = paused.equal_range(key); it != end; ++it)
      if (watches_at_least(p.stall_time, it->second.stall_time) && it->second.steps < p.max_steps)
        take(it->second.job_id, it->second.steps);
    return best;
  }
};

// The columns of `table`, in schema order, as the copy of a job's row
// names them: job_id becomes ?1 (the new job), a rowid alias (runs' run_id)
// is left to SQLite.
std::pair<std::string, std::string> copy_columns(Database& db, const std::string& table) {
  std::string cols, values;
  Stmt st = db.prepare("SELECT name FROM pragma_table_info(?1)");
  st.bind(1, table);
  while (st.step()) {
    const std::string c = st.text(0);
    if (table == "runs" && c == "run_id") continue;
    cols += (cols.empty() ? "" : ", ") + c;
    values += (values.empty() ? "" : ", ") + (c == "job_id" ? std::string("?1") : c);
  }
  return {cols, values};
}

// The study's linked jobs in the order they run (claim_next takes them by
// study_jobs' rowid), and whether that order, read over the jobs the file
// holds (linked jobs it no longer holds are leaving), differs from the file's.
std::vector<std::string> linked_in_run_order(Database& db, std::int64_t study_id) {
  std::vector<std::string> out;
  Stmt st = db.prepare("SELECT job_id FROM study_jobs WHERE study_id = ?1 ORDER BY rowid");
  st.bind(1, study_id);
  while (st.step()) out.push_back(st.text(0));
  return out;
}
bool order_differs(const std::vector<std::string>& linked, const std::vector<JobRecord>& jobs) {
  std::unordered_set<std::string> in_file;
  for (const auto& j : jobs) in_file.insert(j.job_id);
  std::vector<std::string> file_order, run_order;
  std::unordered_set<std::string> seen;
  for (const auto& j : jobs)
    if (seen.insert(j.job_id).second) file_order.push_back(j.job_id);
  for (const auto& id : linked)
    if (in_file.count(id)) run_order.push_back(id);
  return run_order != file_order;
}

}  // namespace

std::int64_t register_study(Database& db, const StudyRecord& study, const std::vector<JobRecord>& jobs, bool whole,
                            MembershipChange* change) {
  std::int64_t study_id = 0;
  MembershipChange ch;
  db.transaction([&] {
    const std::string now = now_iso8601();
    {
      Stmt ex = db.prepare("SELECT count(*) FROM studies WHERE name = ?1");
      ex.bind(1, study.name);
      ex.step();
      ch.existed = ex.int64(0) != 0;
    }
    {
      Stmt st = db.prepare(
          "INSERT INTO studies(name, title, spec_json, created_at, updated_at) VALUES (?1, ?2, ?3, ?4, ?4) "
          "ON CONFLICT(name) DO UPDATE SET title = excluded.title, spec_json = excluded.spec_json, "
          "updated_at = excluded.updated_at");
      st.bind(1, study.name).bind(2, study.title).bind(3, study.spec.dump()).bind(4, now).run();
    }
    {
      Stmt st = db.prepare("SELECT study_id FROM studies WHERE name = ?1");
      st.bind(1, study.name);
      st.step();
      study_id = st.int64(0);
    }
    // One column per parameter, named as in the parameter table (engine/params.cpp,
    // the single list of keys; tests/test_db.cpp checks db/schema.sql against it).
    const auto& table = param_table();
    std::string sql = "INSERT OR IGNORE INTO jobs(job_id, params_json, created_at";
    for (const auto& info : table) sql += ", " + std::string(info.name);
    sql += ") VALUES (?1, ?2, ?3";
    for (std::size_t k = 0; k < table.size(); ++k) sql += ", ?" + std::to_string(k + 4);
    sql += ")";
    Stmt ins = db.prepare(sql);
    Stmt link = db.prepare("INSERT OR IGNORE INTO study_jobs(study_id, job_id) VALUES (?1, ?2)");
    Stmt back = db.prepare("DELETE FROM study_jobs_left WHERE study_id = ?1 AND job_id = ?2");
    // A new job that is an old one with a larger step budget, or watched for
    // longer before a stall, goes on from where the old one ended or paused
    // (its state at a KE check or a checkpoint: the same bits as one run with
    // the new budget and rule); one that repeats a done job takes its record.
    const EarlierJobs earlier(db);
    Stmt carry = db.prepare(
        "INSERT INTO checkpoints(job_id, step, final, blob, saved_at) SELECT ?1, step, 0, blob, ?3 "
        "FROM checkpoints WHERE job_id = ?2");
    // With its start: the earlier job's history and attempts belong to the
    // continued one too (its plot shows the pour; gc of the earlier job,
    // now of no study, takes nothing the continued job needs).
    const auto copy_of = [&](const std::string& t, const std::string& order = "", const std::string& insert = "INSERT") {
      const auto [cols, values] = copy_columns(db, t);
      return db.prepare(insert + " INTO " + t + "(" + cols + ") SELECT " + values + " FROM " + t + " WHERE job_id = ?2" +
                        order);
    };
    Stmt carry_history = copy_of("job_history", "", "INSERT OR IGNORE");
    Stmt carry_runs = copy_of("runs", " ORDER BY run_id");
    // A done job's whole record: what it measured, its final state, and its state.
    Stmt carry_record[] = {copy_of("results"), copy_of("distributions"), copy_of("final_grains"), copy_of("checkpoints")};
    Stmt carry_state = db.prepare(
        "UPDATE jobs SET state = 'done', reason = (SELECT reason FROM jobs WHERE job_id = ?2) WHERE job_id = ?1");
    for (const auto& j : jobs) {
      const nlohmann::json params = params_to_json(j.params);
      ins.reset();
      ins.bind(1, j.job_id).bind(2, params.dump()).bind(3, now);
      for (std::size_t k = 0; k < table.size(); ++k)
        bind_json(ins, static_cast<int>(k + 4), params.at(std::string(table[k].name)));
      ins.run();
      const bool known = db.changes() == 0;
      if (!known)
        if (const auto from = earlier.for_job(params, j.params)) {
          std::vector<Stmt*> copies{&carry_history, &carry_runs};
          if (from->done) {
            for (Stmt& s : carry_record) copies.push_back(&s);
            copies.push_back(&carry_state);
            ++ch.carried;
          } else {
            carry.reset();
            carry.bind(1, j.job_id).bind(2, from->job_id).bind(3, now).run();
            ++ch.continued;
          }
          for (Stmt* s : copies) {
            s->reset();
            s->bind(1, j.job_id).bind(2, from->job_id).run();
          }
        }
      link.reset();
      link.bind(1, study_id).bind(2, j.job_id).run();
      if (db.changes() == 1) {
        ++ch.joined;
        ch.back += known;
        ch.joined_params.push_back(params);
        back.reset();
        back.bind(1, study_id).bind(2, j.job_id).run();
      }
    }
    if (whole) {
      std::set<std::string> current;
      for (const auto& j : jobs) current.insert(j.job_id);
      std::vector<std::string> dropped;
      {
        Stmt linked = db.prepare("SELECT job_id FROM study_jobs WHERE study_id = ?1");
        linked.bind(1, study_id);
        while (linked.step())
          if (!current.count(linked.text(0))) dropped.push_back(linked.text(0));
      }
      Stmt params_of = db.prepare("SELECT params_json FROM jobs WHERE job_id = ?1");
      for (const auto& id : dropped) {
        params_of.reset();
        params_of.bind(1, id);
        if (params_of.step()) ch.left_params.push_back(stored_params(params_of.text(0), id));
      }
      Stmt unlink = db.prepare("DELETE FROM study_jobs WHERE study_id = ?1 AND job_id = ?2");
      Stmt keep = db.prepare(
          "INSERT OR REPLACE INTO study_jobs_left(study_id, job_id, left_at) VALUES (?1, ?2, ?3)");
      for (const auto& id : dropped) {
        unlink.reset();
        unlink.bind(1, study_id).bind(2, id).run();
        keep.reset();
        keep.bind(1, study_id).bind(2, id).bind(3, now).run();
      }
      ch.left = dropped.size();
      // The file's order is the order its jobs run: a study edited to put
      // some cases first (or one whose cases joined at the end) is relinked
      // in the file's order. Only the order changes; no job joins or leaves.
      if (order_differs(linked_in_run_order(db, study_id), jobs)) {
        ch.reordered = ch.existed;
        Stmt clear = db.prepare("DELETE FROM study_jobs WHERE study_id = ?1");
        clear.bind(1, study_id).run();
        for (const auto& j : jobs) {
          link.reset();
          link.bind(1, study_id).bind(2, j.job_id).run();
        }
      }
    }
  });
  if (change) *change = ch;
  return study_id;
}

std::map<std::string, EarlierStart> continues_from(Database& db, const std::vector<JobRecord>& jobs) {
  std::map<std::string, EarlierStart> out;
  const EarlierJobs earlier(db);
  Stmt in_db = db.prepare("SELECT state FROM jobs WHERE job_id = ?1");
  Stmt paused = db.prepare("SELECT max(step) FROM checkpoints WHERE job_id = ?1 AND final = 0");
  for (const auto& j : jobs) {
    in_db.reset();
    in_db.bind(1, j.job_id);
    if (in_db.step()) {
      if (in_db.text(0) != "pending" && in_db.text(0) != "running") continue;
      paused.reset();
      paused.bind(1, j.job_id);
      if (paused.step() && !paused.is_null(0) && paused.int64(0) > 0) out[j.job_id] = {paused.int64(0), ""};
      continue;
    }
    if (const auto from = earlier.for_job(params_to_json(j.params), j.params))
      out[j.job_id] = {from->step, from->done ? from->job_id : ""};
  }
  return out;
}

MembershipChange membership_change(Database& db, const std::string& study, const std::vector<JobRecord>& jobs) {
  MembershipChange ch;
  Stmt st = db.prepare("SELECT sj.job_id FROM study_jobs sj JOIN studies s USING (study_id) WHERE s.name = ?1");
  st.bind(1, study);
  std::set<std::string> linked;
  while (st.step()) linked.insert(st.text(0));
  Stmt ex = db.prepare("SELECT count(*) FROM studies WHERE name = ?1");
  ex.bind(1, study);
  ex.step();
  ch.existed = ex.int64(0) != 0;
  std::map<std::string, const JobRecord*> now;
  for (const auto& j : jobs) now[j.job_id] = &j;
  Stmt known = db.prepare("SELECT count(*) FROM jobs WHERE job_id = ?1");
  for (const auto& [id, j] : now) {
    if (linked.count(id)) continue;
    ++ch.joined;
    ch.joined_params.push_back(params_to_json(j->params));
    known.reset();
    known.bind(1, id);
    known.step();
    ch.back += known.int64(0) != 0;
  }
  Stmt params_of = db.prepare("SELECT params_json FROM jobs WHERE job_id = ?1");
  for (const auto& id : linked) {
    if (now.count(id)) continue;
    ++ch.left;
    params_of.reset();
    params_of.bind(1, id);
    if (params_of.step()) ch.left_params.push_back(stored_params(params_of.text(0), id));
  }
  if (ch.existed) {
    Stmt sid = db.prepare("SELECT study_id FROM studies WHERE name = ?1");
    sid.bind(1, study);
    sid.step();
    // Jobs that would join go at the end before the relink: compare as register_study will.
    std::vector<std::string> order = linked_in_run_order(db, sid.int64(0));
    for (const auto& j : jobs)
      if (!linked.count(j.job_id)) order.push_back(j.job_id);
    ch.reordered = order_differs(order, jobs);
  }
  return ch;
}

void require_study(Database& db, const std::string& study) {
  std::vector<std::string> names;
  Stmt all = db.prepare("SELECT name FROM studies ORDER BY name");
  while (all.step()) names.push_back(all.text(0));
  if (std::find(names.begin(), names.end(), study) != names.end()) return;
  const std::string near = common::closest_name(study, std::vector<std::string_view>(names.begin(), names.end()));
  throw DbError("no study " + study + " in " + db.path() + (near.empty() ? "" : " (did you mean " + near + "?)") +
                " (granstudy studies lists them)");
}

std::size_t forget_study(Database& db, const std::string& study) {
  std::size_t n = 0;
  db.transaction([&] {
    Stmt id = db.prepare("SELECT study_id FROM studies WHERE name = ?1");
    id.bind(1, study);
    if (!id.step()) require_study(db, study);
    const std::int64_t sid = id.int64(0);
    Stmt count = db.prepare("SELECT count(*) FROM study_jobs WHERE study_id = ?1");
    count.bind(1, sid);
    count.step();
    n = static_cast<std::size_t>(count.int64(0));
    for (const char* t : {"study_jobs", "study_jobs_left", "studies"}) {
      Stmt del = db.prepare(std::string("DELETE FROM ") + t + " WHERE study_id = ?1");
      del.bind(1, sid).run();
    }
  });
  return n;
}

GcReport collect_orphans(Database& db, bool dry_run, bool expired) {
  GcReport r;
  db.transaction([&] {
    // The orphans' ids first: jobs in no study and not running (a job some
    // process holds right now), and with `expired` those whose owner is gone;
    // deleting their rows one table after another must not change which they are.
    db.exec("CREATE TEMP TABLE IF NOT EXISTS gc_jobs(job_id TEXT PRIMARY KEY); DELETE FROM temp.gc_jobs");
    db.exec("INSERT INTO temp.gc_jobs SELECT job_id FROM jobs WHERE state <> 'running' "
            "AND job_id NOT IN (SELECT job_id FROM study_jobs)");
    Stmt running = db.prepare(
        "SELECT job_id, coalesce(claimed_by, ''), lease_expires FROM jobs WHERE state = 'running' "
        "AND job_id NOT IN (SELECT job_id FROM study_jobs) ORDER BY job_id");
    Stmt take = db.prepare("INSERT INTO temp.gc_jobs(job_id) VALUES (?1)");
    const double now = now_unix();
    while (running.step()) {
      const std::string owner = running.text(1);
      const std::string why = owner_gone_why(
          owner, running.is_null(2) ? std::nullopt : std::optional<double>(running.real(2)), now);
      if (why.empty()) continue;
      r.abandoned.push_back({running.text(0), owner, why});
      if (expired) {
        take.reset();
        take.bind(1, running.text(0)).run();
      }
    }
    const auto count = [&](const std::string& table) -> std::size_t {
      if (!has_table(db, table)) return 0;  // (a version-2 database, read for a dry run)
      Stmt st = db.prepare("SELECT count(*) FROM " + table + " WHERE job_id IN (SELECT job_id FROM temp.gc_jobs)");
      st.step();
      return static_cast<std::size_t>(st.int64(0));
    };
    r.jobs = count("jobs");
    r.runs = count("runs");
    r.results = count("results");
    r.distributions = count("distributions");
    r.final_grains = count("final_grains");
    r.checkpoints = count("checkpoints");
    r.history_rows = count("job_history");
    r.progress_rows = count("job_progress");
    if (!dry_run && r.jobs > 0)
      for (const char* t : {"job_history", "job_progress", "checkpoints", "final_grains", "distributions", "results",
                            "runs", "study_jobs_left", "jobs"})
        db.exec(std::string("DELETE FROM ") + t + " WHERE job_id IN (SELECT job_id FROM temp.gc_jobs)");
    db.exec("DROP TABLE temp.gc_jobs");
  });
  return r;
}

std::vector<StudySummary> study_summaries(Database& db) {
  std::vector<StudySummary> out;
  Stmt st = db.prepare("SELECT study_id, name, coalesce(title, ''), updated_at, spec_json FROM studies ORDER BY name");
  Stmt states = db.prepare(
      "SELECT j.state, count(*) FROM study_jobs sj JOIN jobs j USING (job_id) WHERE sj.study_id = ?1 GROUP BY j.state");
  // (An attempt before schema 6 counts its wall time; a file of that schema, read-only, has no cpu_s.)
  const std::string cost = has_column(db, "runs", "cpu_s") ? "coalesce(r.cpu_s, r.wall_s)" : "r.wall_s";
  Stmt cpu = db.prepare("SELECT coalesce(sum(" + cost + "), 0) FROM runs r "
                        "WHERE r.job_id IN (SELECT job_id FROM study_jobs WHERE study_id = ?1)");
  const bool left_table = has_table(db, "study_jobs_left");
  while (st.step()) {
    StudySummary s;
    const std::int64_t sid = st.int64(0);
    s.name = st.text(1);
    s.title = st.text(2);
    s.updated_at = st.text(3);
    // The estimate the study file stated (a file from before estimates, or one
    // that cannot be read as JSON, states none).
    const nlohmann::json spec = nlohmann::json::parse(st.text(4), nullptr, false);
    if (spec.is_object() && spec.contains("estimated_cpu_hours") && spec["estimated_cpu_hours"].is_number())
      s.estimated_cpu_hours = spec["estimated_cpu_hours"].get<double>();
    states.reset();
    states.bind(1, sid);
    while (states.step()) s.states.add(stored_state(states.text(0)), static_cast<std::size_t>(states.int64(1)));
    cpu.reset();
    cpu.bind(1, sid);
    cpu.step();
    s.cpu_hours = cpu.real(0) / 3600.0;
    if (left_table) {
      Stmt left = db.prepare("SELECT count(*) FROM study_jobs_left WHERE study_id = ?1");
      left.bind(1, sid);
      left.step();
      s.left = static_cast<std::size_t>(left.int64(0));
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<RecentJob> recent_job_walls(Database& db, std::int64_t study_id, std::size_t most) {
  Stmt st = db.prepare(
      "SELECT SUM(r.wall_s), MAX(r.ended_at) AS last, j.job_id FROM study_jobs s JOIN jobs j ON j.job_id = s.job_id "
      "JOIN runs r ON r.job_id = j.job_id WHERE s.study_id = ?1 AND j.state IN ('done', 'stalled', 'did_not_arrest') "
      "AND r.wall_s IS NOT NULL GROUP BY j.job_id ORDER BY last DESC, j.job_id LIMIT ?2");
  st.bind(1, study_id).bind(2, static_cast<std::int64_t>(most));
  std::vector<RecentJob> walls;
  while (st.step()) walls.push_back({st.real(0), st.text(2)});
  return walls;
}

std::vector<std::string> study_job_ids(Database& db, std::int64_t study_id) {
  Stmt st = db.prepare("SELECT job_id FROM study_jobs WHERE study_id = ?1 ORDER BY rowid");
  st.bind(1, study_id);
  std::vector<std::string> ids;
  while (st.step()) ids.push_back(st.text(0));
  return ids;
}

std::size_t retry_ended_jobs(Database& db, std::int64_t study_id, bool failed, bool stalled) {
  std::size_t n = 0;
  db.transaction([&] {
    std::vector<std::string> ids;
    {
      Stmt pick = db.prepare(
          "SELECT j.job_id FROM study_jobs s JOIN jobs j ON j.job_id = s.job_id WHERE s.study_id = ?1 AND "
          "((?2 AND j.state = 'failed') OR (?3 AND j.state = 'stalled'))");
      pick.bind(1, study_id).bind(2, static_cast<std::int64_t>(failed)).bind(3, static_cast<std::int64_t>(stalled));
      while (pick.step()) ids.push_back(pick.text(0));
    }
    for (const auto& id : ids) {
      // A retried job starts afresh; a stalled one's measurements and final state go with it.
      for (const char* table : {"checkpoints", "distributions", "final_grains", "results"}) {
        Stmt del = db.prepare(std::string("DELETE FROM ") + table + " WHERE job_id = ?1");
        del.bind(1, id).run();
      }
      Stmt up = db.prepare(
          "UPDATE jobs SET state = 'pending', reason = NULL, claimed_by = NULL, lease_expires = NULL WHERE job_id = ?1");
      up.bind(1, id).run();
    }
    n = ids.size();
  });
  return n;
}
}  // namespace granstudy::db
