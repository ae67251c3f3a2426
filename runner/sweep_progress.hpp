// What a sweep tells whoever shows its progress (the terminal board is
// cli/sweep_board.*). The job_* calls come from the worker threads, each
// about the job its worker runs; sweep_started, tick and sweep_ended from the
// thread that called run_study. Implementations are thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/job_state.hpp"
#include "db/store.hpp"
#include "engine/simulation.hpp"

namespace granstudy::runner {

struct SweepStart {
  std::string study;        // its name, and " shard I/N" for a shard
  std::size_t jobs = 0;     // of the study (or shard)
  db::StateCounts states;   // of those jobs, before any runs
  std::size_t retried = 0;  // failed or stalled jobs made pending by --retry-*
  std::string retried_what; // "failed", "stalled", "failed or stalled"
  int concurrency = 1;      // jobs run at once
  std::string db_path;
  db::MembershipChange change;  // how the study's job set changed since its last run
  // Whole-job wall seconds of the study's most recently ended jobs, newest
  // first (db::recent_job_walls): the sweep's ETA before a job ends here.
  std::vector<double> recent_walls;
  // Their estimated costs, aligned (study::estimated_cost, N sqrt(k_n); 0:
  // not known), and the summed estimated cost of the jobs still to end: the
  // sweep's ETA scales wall per cost to what is left, so that a study's
  // stiff jobs are not timed by its soft ones. Empty or 0: by job count.
  std::vector<double> recent_costs;
  double cost_to_go = 0.0;
  // The jobs still to end whose other seeds are done (db::seed_siblings):
  // their count and their seeds' median wall times summed. They are timed by
  // those, and left out of cost_to_go.
  std::size_t known_jobs = 0;
  double known_wall_to_go = 0.0;
};

// "study X changed since its last run: 6 jobs left it (kept in
// study_jobs_left), 6 new", or "" when nothing changed (or it is new).
std::string describe_change(const std::string& study, const db::MembershipChange& c);
// A job's varying keys as "mu=0.5 seed=3" ("(base parameters)" when none vary).
std::string describe(const nlohmann::json& varying);

struct JobStart {
  std::string job_id;
  std::string label;           // its grid and case keys, "eps=0.26 mu=10 seed=3"
  std::int64_t start_step = 0; // > 0: resumed from a checkpoint
  double ke_stop = 0.0;
  // It joined the study in the database after this run read its file
  // (another run of an edited copy added it): one job more than the file's.
  bool joined_later = false;
  double estimated_cost = 0.0;  // study::estimated_cost of its parameters (0: not known)
  std::vector<std::int64_t> seed_siblings_steps;  // its done seeds' steps (db::Claim), for the ETA
  double expected_wall_s = 0.0;  // their median wall time (0: no seed done): what the sweep's ETA counted
};

class SweepProgress {
 public:
  virtual ~SweepProgress() = default;
  virtual void sweep_started(const SweepStart& s) = 0;
  // Every job_started is followed, on the same worker, by one of job_ended,
  // job_paused, job_lost, job_abandoned.
  virtual void job_started(std::size_t worker, const JobStart& j) = 0;
  virtual void job_checked(std::size_t worker, const RunProgress& p) = 0;  // at each KE check
  virtual void job_restarted(std::size_t worker, const std::string& why) = 0;  // its checkpoint was rejected
  virtual void job_ended(std::size_t worker, db::JobState state, const db::Attempt& a) = 0;
  virtual void job_paused(std::size_t worker, std::int64_t step) = 0;  // checkpointed and given back (a signal)
  virtual void job_lost(std::size_t worker) = 0;      // another process holds it now: nothing written
  virtual void job_abandoned(std::size_t worker) = 0; // the storage failed: left for the next run
  virtual void tick() = 0;                            // about 10 times a second: redraw if due
  virtual void sweep_ended() = 0;
};

}  // namespace granstudy::runner
