// What the readers ask of the jobs: states and counts, the jobs of a prefix, a
// final configuration, the ended jobs and why, histories, the live jobs as
// their owners last wrote them, checkpoints of another arithmetic.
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

std::vector<SeedSibling> seed_siblings(Database& db, const std::string& job_id, const nlohmann::json& params) {
  std::vector<SeedSibling> out;
  nlohmann::json mine;
  try {
    mine = canonical_params(params.dump(), job_id);
  } catch (const StoredValueError&) {
    return out;  // (parameters that cannot be read have no siblings; the run reports them)
  }
  mine.erase("seed");
  Stmt sib = db.prepare(
      "SELECT j.job_id, j.params_json, r.steps, coalesce(r.wall_s, 0) FROM jobs j JOIN results r USING (job_id) "
      "WHERE j.state = 'done' AND j.job_id != ?1 AND j.N = ?2 AND j.kn = ?3 AND r.steps > 0");
  sib.bind(1, job_id).bind(2, params.value("N", std::int64_t{0})).bind(3, params.value("kn", 0.0));
  while (sib.step()) {
    try {
      nlohmann::json theirs = canonical_params(sib.text(1), sib.text(0));
      theirs.erase("seed");
      if (theirs == mine) out.push_back({sib.int64(2), sib.real(3)});
    } catch (const StoredValueError&) {
      // (a job whose parameters cannot be read is no sibling; leave_out_unreadable says so)
    }
  }
  return out;
}

}  // namespace granstudy::db
