#include "db/store.hpp"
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
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace granstudy::db {

namespace {

// A table of a newer schema is absent from an older database opened read-only.
bool has_table(Database& db, const std::string& name) {
  Stmt st = db.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?1");
  st.bind(1, name);
  st.step();
  return st.int64(0) != 0;
}

// ?1 of a query over one study or all (NULL: every study).
void bind_study(Stmt& st, const std::optional<std::string>& study) {
  if (study) st.bind(1, *study);
  else st.bind_null(1);
}

// A state as stored: the schema's CHECK admits only JobState's names.
JobState stored_state(const std::string& text) {
  if (const auto s = parse_job_state(text)) return *s;
  throw DbError("a job in state '" + text + "', which this version does not know");
}

void bind_json(Stmt& st, int i, const nlohmann::json& v) {
  if (v.is_null()) st.bind_null(i);
  else if (v.is_boolean()) st.bind(i, static_cast<std::int64_t>(v.get<bool>()));
  else if (v.is_number_integer()) st.bind(i, v.get<std::int64_t>());
  else if (v.is_number()) st.bind(i, v.get<double>());
  else if (v.is_string()) st.bind(i, v.get<std::string>());
  else st.bind(i, v.dump());
}

}  // namespace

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
    // A new job that is an old one with a larger step budget goes on from
    // where the old one ran out (its final state, at a KE check: the same
    // bits as one run with the larger budget).
    const auto ran_out = out_of_steps(db);
    Stmt carry = db.prepare(
        "INSERT INTO checkpoints(job_id, step, final, blob, saved_at) SELECT ?1, step, 0, blob, ?3 "
        "FROM checkpoints WHERE job_id = ?2 AND final = 1");
    // With its start: the earlier job's history and attempts belong to the
    // continued one too (its plot shows the pour; gc of the earlier job,
    // now of no study, takes nothing the continued job needs).
    Stmt carry_history = db.prepare(
        "INSERT OR IGNORE INTO job_history(job_id, step, time, ke_per_grain, rotational_share, contacts_per_grain, "
        "neighbor_builds) SELECT ?1, step, time, ke_per_grain, rotational_share, contacts_per_grain, neighbor_builds "
        "FROM job_history WHERE job_id = ?2");
    Stmt carry_runs = db.prepare(
        "INSERT INTO runs(job_id, status, reason, started_at, ended_at, start_step, steps, wall_s, "
        "particle_steps_per_s, host, granstudy_version, git_rev, compiler, build_type, arithmetic_revision) "
        "SELECT ?1, status, reason, started_at, ended_at, start_step, steps, wall_s, particle_steps_per_s, host, "
        "granstudy_version, git_rev, compiler, build_type, arithmetic_revision FROM runs WHERE job_id = ?2 "
        "ORDER BY run_id");
    for (const auto& j : jobs) {
      const nlohmann::json params = params_to_json(j.params);
      ins.reset();
      ins.bind(1, j.job_id).bind(2, params.dump()).bind(3, now);
      for (std::size_t k = 0; k < table.size(); ++k)
        bind_json(ins, static_cast<int>(k + 4), params.at(std::string(table[k].name)));
      ins.run();
      const bool known = db.changes() == 0;
      if (!known && !ran_out.empty()) {
        const auto it = ran_out.find(without_budget(params));
        if (it != ran_out.end() && it->second.max_steps < j.params.max_steps) {
          carry.reset();
          carry.bind(1, j.job_id).bind(2, it->second.job_id).bind(3, now).run();
          for (Stmt* s : {&carry_history, &carry_runs}) {
            s->reset();
            s->bind(1, j.job_id).bind(2, it->second.job_id).run();
          }
          ++ch.continued;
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
    }
  });
  if (change) *change = ch;
  return study_id;
}

std::map<std::string, std::int64_t> continues_from(Database& db, const std::vector<JobRecord>& jobs) {
  std::map<std::string, std::int64_t> out;
  const auto ran_out = out_of_steps(db);
  Stmt in_db = db.prepare("SELECT state FROM jobs WHERE job_id = ?1");
  Stmt paused = db.prepare("SELECT max(step) FROM checkpoints WHERE job_id = ?1 AND final = 0");
  for (const auto& j : jobs) {
    in_db.reset();
    in_db.bind(1, j.job_id);
    if (in_db.step()) {
      if (in_db.text(0) != "pending" && in_db.text(0) != "running") continue;
      paused.reset();
      paused.bind(1, j.job_id);
      if (paused.step() && !paused.is_null(0) && paused.int64(0) > 0) out[j.job_id] = paused.int64(0);
      continue;
    }
    const auto it = ran_out.find(without_budget(params_to_json(j.params)));
    if (it != ran_out.end() && it->second.max_steps < j.params.max_steps) out[j.job_id] = it->second.max_steps;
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
  return ch;
}

void require_study(Database& db, const std::string& study) {
  std::vector<std::string> names;
  Stmt all = db.prepare("SELECT name FROM studies ORDER BY name");
  while (all.step()) names.push_back(all.text(0));
  if (std::find(names.begin(), names.end(), study) != names.end()) return;
  const std::string near = closest_name(study, std::vector<std::string_view>(names.begin(), names.end()));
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
  Stmt st = db.prepare("SELECT study_id, name, coalesce(title, ''), updated_at FROM studies ORDER BY name");
  Stmt states = db.prepare(
      "SELECT j.state, count(*) FROM study_jobs sj JOIN jobs j USING (job_id) WHERE sj.study_id = ?1 GROUP BY j.state");
  Stmt cpu = db.prepare(
      "SELECT coalesce(sum(r.wall_s), 0) FROM runs r WHERE r.job_id IN (SELECT job_id FROM study_jobs WHERE study_id = ?1)");
  const bool left_table = has_table(db, "study_jobs_left");
  while (st.step()) {
    StudySummary s;
    const std::int64_t sid = st.int64(0);
    s.name = st.text(1);
    s.title = st.text(2);
    s.updated_at = st.text(3);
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

std::optional<Claim> claim_next(Database& db, std::int64_t study_id, const std::string& owner, double lease_s,
                                const BuildInfo& build, bool take_over_running) {
  std::optional<Claim> claim;
  db.transaction([&] {
    const double now = now_unix();
    Stmt pick = db.prepare(
        "SELECT j.job_id, j.params_json, j.state, j.claimed_by, j.lease_expires FROM study_jobs s "
        "JOIN jobs j ON j.job_id = s.job_id WHERE s.study_id = ?1 AND "
        "(j.state = 'pending' OR j.state = 'running') ORDER BY s.rowid");
    pick.bind(1, study_id);
    while (pick.step()) {
      const std::string state = pick.text(2);
      if (state == "running") {
        const std::string holder = pick.text(3);
        const bool expired = pick.is_null(4) || pick.real(4) < now;
        if (holder == owner || !(take_over_running || expired || owner_is_dead(holder))) continue;
      }
      Claim c;
      c.job_id = pick.text(0);
      c.params = stored_params(pick.text(1), c.job_id);
      claim = std::move(c);
      break;
    }
    if (!claim) return;
    {
      Stmt cp = db.prepare("SELECT step, blob FROM checkpoints WHERE job_id = ?1 AND final = 0");
      cp.bind(1, claim->job_id);
      if (cp.step()) {
        claim->start_step = cp.int64(0);
        claim->checkpoint = cp.blob(1);
      }
    }
    {
      // The history goes on from where the job resumes; rows past it were
      // written by a run whose checkpoint is not the one resumed.
      Stmt h = db.prepare("DELETE FROM job_history WHERE job_id = ?1 AND step > ?2");
      h.bind(1, claim->job_id).bind(2, claim->start_step).run();
      Stmt pr = db.prepare("DELETE FROM job_progress WHERE job_id = ?1");
      pr.bind(1, claim->job_id).run();
    }
    {
      // A job that died while running left its run row open: close it.
      Stmt close = db.prepare(
          "UPDATE runs SET status = 'interrupted', reason = 'owner died or lease expired', ended_at = ?2 "
          "WHERE job_id = ?1 AND status = 'running'");
      close.bind(1, claim->job_id).bind(2, now_iso8601()).run();
    }
    Stmt up = db.prepare(
        "UPDATE jobs SET state = 'running', reason = NULL, claimed_by = ?2, lease_expires = ?3 WHERE job_id = ?1");
    up.bind(1, claim->job_id).bind(2, owner).bind(3, now + lease_s).run();
    Stmt run = db.prepare(
        "INSERT INTO runs(job_id, status, started_at, start_step, host, granstudy_version, git_rev, compiler, "
        "build_type, arithmetic_revision) VALUES (?1, 'running', ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
    run.bind(1, claim->job_id).bind(2, now_iso8601()).bind(3, claim->start_step).bind(4, build.host);
    run.bind(5, build.version).bind(6, build.git_rev).bind(7, build.compiler).bind(8, build.build_type);
    run.bind(9, static_cast<std::int64_t>(kArithmeticRevision)).run();
    claim->run_id = db.last_insert_rowid();
  });
  return claim;
}

namespace {
// Inside a transaction: does `owner` still hold the job? Every write that
// advances or finishes a job asks first, so that a process that lost its
// lease (stopped, then another took the job over) writes nothing.
bool holds_claim(Database& db, const std::string& job_id, const std::string& owner) {
  Stmt who = db.prepare("SELECT claimed_by FROM jobs WHERE job_id = ?1 AND state = 'running'");
  who.bind(1, job_id);
  return who.step() && !who.is_null(0) && who.text(0) == owner;
}
}  // namespace

bool save_checkpoint(Database& db, const std::string& job_id, const std::string& owner, std::int64_t step,
                     const std::string& blob, double lease_s) {
  bool ours = false;
  db.transaction([&] {
    ours = holds_claim(db, job_id, owner);
    if (!ours) return;
    Stmt st = db.prepare(
        "INSERT INTO checkpoints(job_id, step, final, blob, saved_at) VALUES (?1, ?2, 0, ?3, ?4) "
        "ON CONFLICT(job_id) DO UPDATE SET step = excluded.step, final = 0, blob = excluded.blob, "
        "saved_at = excluded.saved_at");
    st.bind(1, job_id).bind(2, step).bind_blob(3, blob).bind(4, now_iso8601()).run();
    Stmt lease = db.prepare("UPDATE jobs SET lease_expires = ?2 WHERE job_id = ?1");
    lease.bind(1, job_id).bind(2, now_unix() + lease_s).run();
  });
  return ours;
}

namespace {
void insert_history(Database& db, const std::string& job_id, const std::vector<Thermo>& rows) {
  Stmt st = db.prepare(
      "INSERT OR REPLACE INTO job_history(job_id, step, time, ke_per_grain, rotational_share, contacts_per_grain, "
      "neighbor_builds) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
  for (const Thermo& t : rows) {
    st.reset();
    st.bind(1, job_id).bind(2, t.step).bind(3, t.time).bind(4, t.ke_per_grain).bind(5, t.rotational_share);
    st.bind(6, t.contacts_per_grain).bind(7, t.neighbor_builds).run();
  }
}

void clear_progress(Database& db, const std::string& job_id) {
  Stmt st = db.prepare("DELETE FROM job_progress WHERE job_id = ?1");
  st.bind(1, job_id).run();
}
}  // namespace

bool record_progress(Database& db, const std::string& job_id, const std::string& owner,
                     const std::vector<Thermo>& rows, const JobProgress& now) {
  bool ours = false;
  db.transaction([&] {
    ours = holds_claim(db, job_id, owner);
    if (!ours) return;
    insert_history(db, job_id, rows);
    Stmt st = db.prepare(
        "INSERT OR REPLACE INTO job_progress(job_id, step, ke_per_grain, ke_stop, steps_per_s, eta_s, written_at) "
        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    st.bind(1, job_id).bind(2, now.step).bind(3, now.ke_per_grain).bind(4, now.ke_stop).bind(5, now.steps_per_s);
    if (now.eta_s && std::isfinite(*now.eta_s)) st.bind(6, *now.eta_s);
    else st.bind_null(6);
    st.bind(7, now_iso8601()).run();
  });
  return ours;
}

namespace {
void close_run(Database& db, std::int64_t run_id, const Attempt& a) {
  Stmt st = db.prepare(
      "UPDATE runs SET status = ?2, reason = ?3, ended_at = ?4, steps = ?5, wall_s = ?6, "
      "particle_steps_per_s = ?7, start_step = coalesce(?8, start_step) WHERE run_id = ?1");
  st.bind(1, run_id).bind(2, std::string(to_string(a.status)));
  if (a.reason.empty()) st.bind_null(3);
  else st.bind(3, a.reason);
  st.bind(4, now_iso8601()).bind(5, a.steps).bind(6, a.wall_s).bind(7, a.particle_steps_per_s);
  if (a.start_step) st.bind(8, *a.start_step);
  else st.bind_null(8);
  st.run();
}
}  // namespace

bool release_job(Database& db, const Claim& claim, const std::string& owner, const Attempt& attempt) {
  bool ours = false;
  db.transaction([&] {
    ours = holds_claim(db, claim.job_id, owner);
    if (!ours) return;
    close_run(db, claim.run_id, attempt);
    clear_progress(db, claim.job_id);
    Stmt st = db.prepare(
        "UPDATE jobs SET state = 'pending', claimed_by = NULL, lease_expires = NULL "
        "WHERE job_id = ?1 AND claimed_by = ?2");
    st.bind(1, claim.job_id).bind(2, owner).run();
  });
  return ours;
}

bool finish_job(Database& db, const Claim& claim, const std::string& owner, const Finished& f) {
  bool ours = false;
  db.transaction([&] {
    ours = holds_claim(db, claim.job_id, owner);
    if (!ours) return;
    close_run(db, claim.run_id, f.attempt);
    insert_history(db, claim.job_id, f.history);
    clear_progress(db, claim.job_id);
    const JobState state = job_state_after(f.attempt.status);
    {
      Stmt st = db.prepare(
          "UPDATE jobs SET state = ?3, reason = ?4, claimed_by = NULL, lease_expires = NULL "
          "WHERE job_id = ?1 AND claimed_by = ?2");
      st.bind(1, claim.job_id).bind(2, owner).bind(3, std::string(to_string(state)));
      if (state == JobState::done) st.bind_null(4);
      else if (state == JobState::stalled || state == JobState::did_not_arrest) st.bind(4, f.attempt.reason);
      else st.bind(4, std::string(to_string(f.attempt.status)) + ": " + f.attempt.reason);
      st.run();
    }
    for (const char* t : {"results", "distributions", "final_grains"}) {
      Stmt del = db.prepare(std::string("DELETE FROM ") + t + " WHERE job_id = ?1");
      del.bind(1, claim.job_id).run();
    }
    if (!f.final_checkpoint.empty()) {
      Stmt st = db.prepare(
          "INSERT INTO checkpoints(job_id, step, final, blob, saved_at) VALUES (?1, ?2, 1, ?3, ?4) "
          "ON CONFLICT(job_id) DO UPDATE SET step = excluded.step, final = 1, blob = excluded.blob, "
          "saved_at = excluded.saved_at");
      st.bind(1, claim.job_id).bind(2, f.attempt.steps).bind_blob(3, f.final_checkpoint).bind(4, now_iso8601()).run();
    }
    if (f.measurements) {
      const Measurements& m = *f.measurements;
      auto opt = [](double x) { return std::isfinite(x) ? std::optional<double>(x) : std::nullopt; };
      Stmt st = db.prepare(
          "INSERT INTO results(job_id, coordination_number, phi_final, n_bulk, surface_height, bulk_lo, bulk_hi, "
          "contacts, bulk_contacts, mean_overlap, max_overlap, sliding_fraction, steps, ke_per_grain, wall_s, "
          "n_mobile, n_bed, box_x, box_y, dt, gamma_n) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, "
          "?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21)");
      st.bind(1, claim.job_id).bind_optional(2, opt(m.coordination_number)).bind_optional(3, opt(m.phi_final));
      st.bind(4, m.n_bulk).bind(5, m.surface_height).bind(6, m.bulk_lo).bind(7, m.bulk_hi);
      st.bind(8, m.contacts).bind(9, m.bulk_contacts).bind(10, m.mean_overlap).bind(11, m.max_overlap);
      st.bind(12, m.sliding_fraction).bind(13, f.attempt.steps).bind(14, f.ke_per_grain).bind(15, f.total_wall_s);
      const auto nm = f.final_state ? static_cast<std::int64_t>(f.final_state->n_mobile) : 0;
      const auto nb = f.final_state ? static_cast<std::int64_t>(f.final_state->n_bed()) : 0;
      st.bind(16, nm).bind(17, nb);
      st.bind(18, f.final_state ? f.final_state->Lx : 0.0).bind(19, f.final_state ? f.final_state->Ly : 0.0);
      st.bind(20, f.dt).bind(21, f.gamma_n).run();
      Stmt d = db.prepare("INSERT INTO distributions(job_id, kind, bin, lo, hi, value) VALUES (?1, ?2, ?3, ?4, ?5, ?6)");
      for (const auto& dist : m.distributions)
        for (std::size_t b = 0; b < dist.value.size(); ++b) {
          d.reset();
          d.bind(1, claim.job_id).bind(2, dist.kind).bind(3, static_cast<std::int64_t>(b));
          d.bind(4, dist.lo[b]).bind(5, dist.hi[b]).bind(6, dist.value[b]).run();
        }
    }
    if (f.final_state) {
      const GrainState& s = *f.final_state;
      Stmt g = db.prepare(
          "INSERT INTO final_grains(job_id, id, type, x, y, z, radius, vx, vy, vz) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
      for (std::size_t i = 0; i < s.size(); ++i) {
        g.reset();
        const double x = wrap_periodic(s.x[i].x, s.Lx);
        const double y = wrap_periodic(s.x[i].y, s.Ly);
        g.bind(1, claim.job_id).bind(2, static_cast<std::int64_t>(s.tag[i]) + 1).bind(3, s.is_bed(i) ? 2 : 1);
        g.bind(4, x).bind(5, y).bind(6, s.x[i].z).bind(7, s.radius[i]);
        g.bind(8, s.v[i].x).bind(9, s.v[i].y).bind(10, s.v[i].z).run();
      }
    }
  });
  return ours;
}

void renew_leases(Database& db, const std::string& owner, double lease_s) {
  db.transaction([&] {
    Stmt st = db.prepare("UPDATE jobs SET lease_expires = ?2 WHERE claimed_by = ?1 AND state = 'running'");
    st.bind(1, owner).bind(2, now_unix() + lease_s).run();
  });
}

std::vector<StateCount> job_states(Database& db, const std::optional<std::string>& study) {
  std::vector<StateCount> out;
  Stmt st = db.prepare(
      "SELECT * FROM (SELECT s.name, j.state, count(*) FROM studies s JOIN study_jobs sj ON sj.study_id = s.study_id "
      "JOIN jobs j ON j.job_id = sj.job_id WHERE ?1 IS NULL OR s.name = ?1 GROUP BY s.name, j.state "
      "ORDER BY s.name, j.state) "
      // Every study asked for: the jobs of no study too, as a block of their own, last.
      "UNION ALL SELECT * FROM (SELECT '', state, count(*) FROM jobs WHERE ?1 IS NULL AND job_id NOT IN "
      "(SELECT job_id FROM study_jobs) GROUP BY state ORDER BY state)");
  bind_study(st, study);
  while (st.step()) out.push_back({st.text(0), stored_state(st.text(1)), st.int64(2)});
  return out;
}

std::vector<std::pair<std::string, JobState>> states_of(Database& db, const std::vector<std::string>& job_ids) {
  std::vector<std::pair<std::string, JobState>> out;
  const double now = now_unix();
  const auto state_of = [&](Stmt& st, int c) {
    JobState state = stored_state(st.text(c));
    if (state == JobState::running && (st.is_null(c + 2) || st.real(c + 2) < now || owner_is_dead(st.text(c + 1))))
      state = JobState::interrupted;
    return state;
  };
  if (job_ids.size() < 2000) {
    Stmt st = db.prepare("SELECT state, claimed_by, lease_expires FROM jobs WHERE job_id = ?1");
    for (const auto& id : job_ids) {
      st.reset();
      st.bind(1, id);
      if (st.step()) out.emplace_back(id, state_of(st, 0));
    }
    return out;
  }
  // Many ids (a 10^5-job study): one scan of the table beats a lookup each.
  std::unordered_map<std::string, JobState> found;
  found.reserve(job_ids.size());
  const std::unordered_set<std::string> wanted(job_ids.begin(), job_ids.end());
  Stmt st = db.prepare("SELECT job_id, state, claimed_by, lease_expires FROM jobs");
  while (st.step()) {
    std::string id = st.text(0);
    if (wanted.count(id)) found.emplace(std::move(id), state_of(st, 1));
  }
  for (const auto& id : job_ids)
    if (auto it = found.find(id); it != found.end()) out.emplace_back(id, it->second);
  return out;
}

std::vector<std::string> jobs_with_prefix(Database& db, const std::string& prefix) {
  std::vector<std::string> out;
  Stmt st = db.prepare("SELECT job_id FROM jobs WHERE substr(job_id, 1, length(?1)) = ?1 ORDER BY job_id");
  st.bind(1, prefix);
  while (st.step()) out.push_back(st.text(0));
  return out;
}

std::optional<FinalConfiguration> final_configuration(Database& db, const std::string& job_id) {
  FinalConfiguration fc;
  {
    Stmt box = db.prepare("SELECT box_x, box_y, steps FROM results WHERE job_id = ?1");
    box.bind(1, job_id);
    if (!box.step()) return std::nullopt;
    fc.state.Lx = box.real(0);
    fc.state.Ly = box.real(1);
    fc.steps = box.int64(2);
  }
  // Mobile grains (type 1) first, then the bed, each by id: the engine's order.
  Stmt g = db.prepare(
      "SELECT id, type, x, y, z, radius, vx, vy, vz FROM final_grains WHERE job_id = ?1 ORDER BY type, id");
  g.bind(1, job_id);
  GrainState& s = fc.state;
  while (g.step()) {
    const std::size_t i = s.x.size();
    s.resize(i + 1);
    s.tag[i] = static_cast<std::int32_t>(g.int64(0) - 1);
    if (g.int64(1) == 1) s.n_mobile = i + 1;
    s.x[i] = {g.real(2), g.real(3), g.real(4)};
    s.radius[i] = g.real(5);
    s.mass[i] = unit_density_mass(s.radius[i]);
    s.v[i] = {g.real(6), g.real(7), g.real(8)};
  }
  s.refresh_derived();
  return fc;
}

std::vector<EndedJob> jobs_ended_as(Database& db, JobState state, const std::optional<std::string>& study) {
  std::vector<EndedJob> out;
  Stmt st = db.prepare(
      "SELECT j.job_id, coalesce(j.reason, ''), coalesce((SELECT group_concat(s.name, ', ') FROM study_jobs sj "
      "JOIN studies s ON s.study_id = sj.study_id WHERE sj.job_id = j.job_id), '') FROM jobs j WHERE j.state = ?2 "
      "AND (?1 IS NULL OR j.job_id IN "
      "(SELECT job_id FROM study_jobs sj JOIN studies s ON s.study_id = sj.study_id WHERE s.name = ?1)) "
      "ORDER BY j.job_id");
  bind_study(st, study);
  st.bind(2, std::string(to_string(state)));
  while (st.step()) out.push_back({st.text(0), st.text(1), st.text(2)});
  return out;
}

std::vector<Thermo> job_history(Database& db, const std::string& job_id) {
  std::vector<Thermo> out;
  if (!has_table(db, "job_history")) return out;
  Stmt st = db.prepare(
      "SELECT step, time, ke_per_grain, rotational_share, contacts_per_grain, neighbor_builds FROM job_history "
      "WHERE job_id = ?1 ORDER BY step");
  st.bind(1, job_id);
  while (st.step())
    out.push_back({st.int64(0), st.real(1), st.real(2), st.real(3), st.real(4), st.int64(5)});
  return out;
}

std::vector<LiveJob> live_jobs(Database& db, const std::optional<std::string>& study) {
  std::vector<LiveJob> out;
  const std::string in_study =
      "(?1 IS NULL OR j.job_id IN (SELECT job_id FROM study_jobs sj JOIN studies s USING (study_id) WHERE s.name = ?1))";
  {
    const bool progress = has_table(db, "job_progress");
    Stmt st = db.prepare(std::string("SELECT j.job_id, ") +
                         (progress ? "p.step, p.ke_per_grain, p.ke_stop, p.steps_per_s, p.eta_s, p.written_at, "
                                     "coalesce(j.claimed_by, ''), j.lease_expires "
                                     "FROM jobs j LEFT JOIN job_progress p USING (job_id) "
                                   : "NULL, NULL, NULL, NULL, NULL, NULL, coalesce(j.claimed_by, ''), j.lease_expires "
                                     "FROM jobs j ") +
                         "WHERE j.state = 'running' AND " + in_study + " ORDER BY j.job_id");
    bind_study(st, study);
    const double now = now_unix();
    while (st.step()) {
      LiveJob l;
      l.job_id = st.text(0);
      l.running = true;
      l.recorded = progress;
      l.owner = st.text(7);
      l.owner_gone = owner_gone_why(l.owner, st.is_null(8) ? std::nullopt : std::optional<double>(st.real(8)), now);
      if (!st.is_null(1)) {
        JobProgress p;
        p.step = st.int64(1);
        p.ke_per_grain = st.real(2);
        p.ke_stop = st.real(3);
        p.steps_per_s = st.real(4);
        if (!st.is_null(5)) p.eta_s = st.real(5);
        l.progress = p;
        l.written_at = st.text(6);
      }
      out.push_back(std::move(l));
    }
  }
  Stmt st = db.prepare("SELECT j.job_id, c.step FROM jobs j JOIN checkpoints c USING (job_id) "
                       "WHERE j.state = 'pending' AND c.final = 0 AND " + in_study + " ORDER BY j.job_id");
  bind_study(st, study);
  while (st.step()) {
    LiveJob l;
    l.job_id = st.text(0);
    l.paused_at = st.int64(1);
    out.push_back(std::move(l));
  }
  return out;
}

OtherArithmetic checkpoints_of_other_arithmetic(Database& db, const std::vector<std::string>& job_ids) {
  const std::set<std::string> wanted(job_ids.begin(), job_ids.end());
  OtherArithmetic o;
  // The header alone (engine/checkpoint.hpp): magic, u32 version, u32 revision from version 3 on.
  Stmt st = db.prepare(
      "SELECT c.job_id, substr(c.blob, 1, 16), (SELECT git_rev FROM runs r WHERE r.job_id = c.job_id "
      "ORDER BY r.run_id DESC LIMIT 1) FROM checkpoints c JOIN jobs j USING (job_id) "
      "WHERE j.state IN ('pending', 'running') ORDER BY c.job_id");
  while (st.step()) {
    if (!wanted.count(st.text(0))) continue;
    const std::string head = st.blob(1);
    if (head.size() < 16) continue;
    std::uint32_t version = 0, revision = 1;
    std::memcpy(&version, head.data() + 8, 4);
    if (version >= 3) std::memcpy(&revision, head.data() + 12, 4);
    if (revision == kArithmeticRevision) continue;
    ++o.jobs;
    o.revisions.insert(revision);
    if (!st.is_null(2)) o.git_revs.insert(st.text(2));
  }
  return o;
}

std::string describe_other_arithmetic(const OtherArithmetic& o) {
  if (o.jobs == 0) return "";
  std::string revs, gits;
  for (auto r : o.revisions) revs += (revs.empty() ? "" : ", ") + std::to_string(r);
  for (const auto& g : o.git_revs) gits += (gits.empty() ? "" : ", ") + g;
  return common::count_of(o.jobs, "job") + (o.jobs == 1 ? " has a checkpoint" : " have checkpoints") +
         " of engine arithmetic revision " + revs + (gits.empty() ? "" : " (last run by git " + gits + ")") +
         "; this binary's is " + std::to_string(kArithmeticRevision) +
         " and restarts them from step 0. To continue them, run the binary that wrote them.";
}

}  // namespace granstudy::db

