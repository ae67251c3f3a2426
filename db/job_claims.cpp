// A job's claim and lease: taking the next job, its checkpoints and live
// progress while it runs, and the leases its owner renews.
#include "db/store.hpp"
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
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace granstudy::db {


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
    for (const SeedSibling& s : seed_siblings(db, claim->job_id, claim->params)) {
      claim->seed_siblings_steps.push_back(s.steps);
      claim->seed_siblings_wall_s.push_back(s.wall_s);
    }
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


void renew_leases(Database& db, const std::string& owner, double lease_s) {
  db.transaction([&] {
    Stmt st = db.prepare("UPDATE jobs SET lease_expires = ?2 WHERE claimed_by = ?1 AND state = 'running'");
    st.bind(1, owner).bind(2, now_unix() + lease_s).run();
  });
}

}  // namespace granstudy::db
