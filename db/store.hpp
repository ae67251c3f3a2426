// What the runner stores and reads, as transactions over the schema
// (db/schema.sql). Every state change of a job is one transaction.
#pragma once

#include <cstdint>
#include <map>
#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/database.hpp"
#include "db/host.hpp"
#include "db/job_state.hpp"
#include "engine/measure.hpp"
#include "engine/params.hpp"
#include "engine/state.hpp"
#include "engine/thermo.hpp"

namespace granstudy::db {

struct JobRecord {
  std::string job_id;
  SimParams params;  // stored as params_to_json (every key, defaults filled), one job at a time
};

struct StudyRecord {
  std::string name, title;
  nlohmann::json spec;
};

struct Claim {
  std::string job_id;
  nlohmann::json params;
  std::optional<std::string> checkpoint;  // resume from here when set
  std::int64_t start_step = 0;
  std::int64_t run_id = 0;
  // The done jobs with its parameters but another seed (seed_siblings): what
  // it will likely take, for its ETA (runner/ke_trend.hpp). Empty: none done yet.
  std::vector<std::int64_t> seed_siblings_steps;
  std::vector<double> seed_siblings_wall_s;  // aligned: each one's whole wall time
};

struct Attempt {
  RunStatus status = RunStatus::failed;  // how the run ended (runs.status); the job's state follows (job_state_after)
  std::string reason;
  std::int64_t steps = 0;
  double wall_s = 0.0;  // this attempt
  double particle_steps_per_s = 0.0;
  // The step this attempt really started from, when it differs from the
  // claim's (a rejected checkpoint: the job started over from step 0).
  std::optional<std::int64_t> start_step;
  // The CPU seconds of the thread that ran this attempt (NaN: not measured):
  // the wall time less what other work took from its core.
  double cpu_s = std::numeric_limits<double>::quiet_NaN();
};

struct Finished {
  Attempt attempt;
  std::vector<Thermo> history;               // rows not yet written, the last check included
  double total_wall_s = 0.0;
  double ke_per_grain = 0.0, dt = 0.0, gamma_n = 0.0;
  std::optional<Measurements> measurements;  // for converged and stalled jobs
  const GrainState* final_state = nullptr;   // stored in final_grains when set
  std::string final_checkpoint;              // the end state, kept for re-analysis
};

// Insert the study (or update its title and spec) and its jobs; returns study_id.
// With `whole` (the study's complete job list, not a shard's), jobs of an
// earlier version of the study that the list no longer holds leave it: they
// move to study_jobs_left (their rows and results stay: another study may
// share them; `gc` removes jobs of no study), so that an edited study neither
// runs nor draws a case it dropped.
// How a study's job set changed when it was registered (or would change:
// membership_change, for --dry-run). `continued`: new jobs that are an old
// job with a larger max_steps that ran out of steps, or with a longer
// stall_time that stalled, or one paused under another budget or a shorter
// stall rule: they resume from its state. `carried`: new jobs that repeat a
// done job (the same parameters but for a longer stall_time or a budget of
// at least its steps: the same run, bit for bit): its record is theirs.
struct MembershipChange {
  bool existed = false;  // the study was in the database before
  std::size_t joined = 0, left = 0, continued = 0, carried = 0;
  std::size_t back = 0;  // of `joined`, jobs the database held already (an edit undone): not new
  // The file orders its jobs otherwise than they ran: they now run in the
  // file's order (with `whole` only; the jobs that joined count in `joined`).
  bool reordered = false;
  // The parameter sets (every key, defaults filled) of the jobs that joined
  // and of those that left, in job-id order: what an edit changed.
  std::vector<nlohmann::json> joined_params, left_params;
};
std::int64_t register_study(Database& db, const StudyRecord& study, const std::vector<JobRecord>& jobs,
                            bool whole = true, MembershipChange* change = nullptr);
MembershipChange membership_change(Database& db, const std::string& study, const std::vector<JobRecord>& jobs);
// Where each job would start when run now, by job id: a paused job's
// checkpoint, or (for a job not yet in the database) the state of an
// earlier job it goes on from (MembershipChange::continued; register_study
// carries that state over), or a done job whose record it would take
// (MembershipChange::carried: `done_as` that job's id, `step` its last).
// Jobs starting at step 0 are not listed.
struct EarlierStart {
  std::int64_t step = 0;
  std::string done_as;
};
std::map<std::string, EarlierStart> continues_from(Database& db, const std::vector<JobRecord>& jobs);

// Throws DbError "no study NAME in FILE (did you mean N?) (granstudy studies
// lists them)" unless the database holds a study of that name: the one
// message of every command that takes a study's name.
void require_study(Database& db, const std::string& study);

// `granstudy forget STUDY`: the study and its membership (study_jobs and
// study_jobs_left) go; its jobs stay, shared or orphaned (gc). Returns how
// many jobs were its members; DbError for an unknown study.
std::size_t forget_study(Database& db, const std::string& study);

// `granstudy gc`: the jobs that belong to no study (and are not running),
// with every row of theirs; with dry_run only counted. A job of no study left
// `running` by an owner that is gone (host.hpp owner_gone_why) is listed, and
// deleted too with `expired`.
struct GcReport {
  std::size_t jobs = 0, runs = 0, results = 0, distributions = 0, final_grains = 0, checkpoints = 0,
              history_rows = 0, progress_rows = 0;
  struct Abandoned {
    std::string job_id, owner, why;
  };
  std::vector<Abandoned> abandoned;  // running, of no study, owner gone
};
GcReport collect_orphans(Database& db, bool dry_run, bool expired = false);

// `granstudy studies`: each study with its jobs by state and the CPU time of
// every attempt at them (hours, one core per job).
struct StudySummary {
  std::string name, title, updated_at;
  StateCounts states;
  double cpu_hours = 0.0;            // measured: every run of its jobs
  double estimated_cpu_hours = 0.0;  // the study file's, as last run (0: it states none)
  std::size_t left = 0;  // jobs that left it (study_jobs_left)
};
std::vector<StudySummary> study_summaries(Database& db);

// The wall seconds of the study's most recently ended (done or stalled) jobs,
// each summed over all its attempts (a resumed job's whole cost), newest
// first, at most `most`: what a sweep started in a new process estimates its
// remaining jobs from until one ends in it (cli/sweep_board.hpp).
struct RecentJob {
  double wall_s = 0.0;
  std::string job_id;
};
std::vector<RecentJob> recent_job_walls(Database& db, std::int64_t study_id, std::size_t most);

// The done jobs with these parameters but another seed (the same parameters
// once the seed is set aside, compared canonical, so that a job stored before
// a key existed matches), job_id itself aside: the steps and whole wall time
// each took, what a job of these parameters will likely take (its ETA).
struct SeedSibling {
  std::int64_t steps = 0;
  double wall_s = 0.0;  // all its attempts (results.wall_s)
};
std::vector<SeedSibling> seed_siblings(Database& db, const std::string& job_id, const nlohmann::json& params);

// The jobs the database holds for the study now, in the order they joined it
// (claim_next's order). More than a run's own study file holds when another
// run of an edited copy added jobs meanwhile; a run claims those too.
std::vector<std::string> study_job_ids(Database& db, std::int64_t study_id);

// Make the study's failed jobs (and/or its stalled ones) pending again, to run
// afresh from step 0: their checkpoints go, and a stalled job's measurements
// and final state. Once, before a run claims any job, so that a job that
// fails or stalls again in that run is not retried over and over. Returns
// how many were reset.
std::size_t retry_ended_jobs(Database& db, std::int64_t study_id, bool failed, bool stalled);

// Claim the next runnable job of a study for `owner`: pending ones, and
// running ones whose lease expired or whose owner process on this host is
// gone. With take_over_running, any running job of
// another owner too: for a file that by construction has one writer at a time
// (a Slurm array task's shard, requeued after its node died). Opens a run
// row. Empty when nothing is left.
std::optional<Claim> claim_next(Database& db, std::int64_t study_id, const std::string& owner, double lease_s,
                                const BuildInfo& build, bool take_over_running = false);

// Store a checkpoint and renew the lease; false if the job is no longer ours.
bool save_checkpoint(Database& db, const std::string& job_id, const std::string& owner, std::int64_t step,
                     const std::string& blob, double lease_s);

// A running job's progress, as its owner writes it with each checkpoint.
struct JobProgress {
  std::int64_t step = 0;
  double ke_per_grain = 0.0, ke_stop = 0.0, steps_per_s = 0.0;
  std::optional<double> eta_s;  // none: no estimate yet
};

// Append history rows (job_history) and set the job's progress, in one
// transaction; false, and nothing written, if the job is no longer ours.
bool record_progress(Database& db, const std::string& job_id, const std::string& owner,
                     const std::vector<Thermo>& rows, const JobProgress& now);

// A job's history, by step (empty for a job without one, or a database of
// schema 2 opened read-only).
std::vector<Thermo> job_history(Database& db, const std::string& job_id);

// The jobs that are running (with the progress their owners last wrote, if
// any yet) or paused (pending with a checkpoint), of one study or of all.
struct LiveJob {
  std::string job_id;
  bool running = false;
  std::optional<JobProgress> progress;  // running: as written at written_at
  std::string written_at;
  bool recorded = true;                 // false: a schema-2 database, whose writer records no progress
  std::int64_t paused_at = 0;           // not running: the checkpoint's step
  std::string owner;                    // running: claimed_by, host:pid:start:nonce
  std::string owner_gone;               // running: why its owner is gone (host.hpp owner_gone_why); empty: alive
};
std::vector<LiveJob> live_jobs(Database& db, const std::optional<std::string>& study);

// Give a paused job back (pending), closing its run row as interrupted.
// False, and nothing written, if the job is no longer ours.
bool release_job(Database& db, const Claim& claim, const std::string& owner, const Attempt& attempt);

// Record the end of a job: run row, job state, results, distributions, final
// grains, final checkpoint, in one transaction that first checks the claim is
// still `owner`'s: false, and nothing written, if another process holds the
// job now (this one lost its lease while stopped).
bool finish_job(Database& db, const Claim& claim, const std::string& owner, const Finished& f);

void renew_leases(Database& db, const std::string& owner, double lease_s);

struct StateCount {
  std::string study;  // empty: the jobs of no study (listed when every study is asked for)
  JobState state = JobState::pending;
  std::int64_t count = 0;
};
std::vector<StateCount> job_states(Database& db, const std::optional<std::string>& study);

// The state of each of these jobs (absent ones are not listed); a running
// job whose lease ran out or whose owner is gone reads as interrupted.
std::vector<std::pair<std::string, JobState>> states_of(Database& db, const std::vector<std::string>& job_ids);

// Jobs among `job_ids`, not ended, whose checkpoint another engine arithmetic
// revision wrote (engine/arithmetic.hpp): this binary restarts them from step
// 0. `git_revs`: the builds that last ran them, to name the binary that
// would continue them.
struct OtherArithmetic {
  std::size_t jobs = 0;
  std::set<std::uint32_t> revisions;
  std::set<std::string> git_revs;
};
OtherArithmetic checkpoints_of_other_arithmetic(Database& db, const std::vector<std::string>& job_ids);
// "2 jobs have checkpoints of engine arithmetic revision 2 (git 1a2b3c4): ...", or "" for none.
std::string describe_other_arithmetic(const OtherArithmetic& o);

// The ids of the jobs whose id starts with `prefix`, in order.
std::vector<std::string> jobs_with_prefix(Database& db, const std::string& prefix);

// A done job's final configuration from final_grains (positions, radii,
// velocities; mobile grains first, as the engine holds them), and its steps.
struct FinalConfiguration {
  GrainState state;
  std::int64_t steps = 0;
};
std::optional<FinalConfiguration> final_configuration(Database& db, const std::string& job_id);

struct EndedJob {
  std::string job_id;
  std::string reason;
  std::string studies;  // the studies it belongs to, ", "-joined; empty: of no study
};
// The jobs that ended in `state` (failed or stalled) with the reason
// recorded, of one study or of all.
std::vector<EndedJob> jobs_ended_as(Database& db, JobState state, const std::optional<std::string>& study);

}  // namespace granstudy::db
