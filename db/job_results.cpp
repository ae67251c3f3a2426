// How a job's attempt ends: given back (paused, interrupted) or finished, its
// results, distributions, final grains, history and state written in one
// transaction by the owner that still holds it.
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

namespace {
void close_run(Database& db, std::int64_t run_id, const Attempt& a) {
  Stmt st = db.prepare(
      "UPDATE runs SET status = ?2, reason = ?3, ended_at = ?4, steps = ?5, wall_s = ?6, "
      "particle_steps_per_s = ?7, start_step = coalesce(?8, start_step), cpu_s = ?9 WHERE run_id = ?1");
  st.bind(1, run_id).bind(2, std::string(to_string(a.status)));
  if (a.reason.empty()) st.bind_null(3);
  else st.bind(3, a.reason);
  st.bind(4, now_iso8601()).bind(5, a.steps).bind(6, a.wall_s).bind(7, a.particle_steps_per_s);
  if (a.start_step) st.bind(8, *a.start_step);
  else st.bind_null(8);
  if (std::isfinite(a.cpu_s)) st.bind(9, a.cpu_s);
  else st.bind_null(9);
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
}  // namespace granstudy::db
