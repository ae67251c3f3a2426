#include "common/text.hpp"
#include "runner/runner.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <unordered_map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>

#include "db/store.hpp"
#include "engine/checkpoint.hpp"
#include "engine/measure.hpp"
#include "engine/simulation.hpp"
#include "runner/ke_trend.hpp"
#include "runner/signals.hpp"
#include "runner/sweep_progress.hpp"
#include "runner/writer.hpp"

namespace granstudy::runner {

using study::Job;
using study::Study;

using clock_type = std::chrono::steady_clock;

namespace {

std::string describe(const nlohmann::json& varying) {
  std::string s;
  for (const auto& [k, v] : varying.items()) {
    if (!s.empty()) s += " ";
    s += k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  return s.empty() ? "(base parameters)" : s;
}

// The first storage error (disk full, I/O error, read-only file): every
// worker stops, no job is marked failed for it, the process exits 1.
struct StorageHealth {
  std::atomic<bool> failed{false};
  std::mutex error_mutex;  // guards error and busy
  std::string error;
  bool busy = false;  // the first error was a lock held past the busy timeout, not broken storage
};

// Shows nothing: for a sweep run without progress (RunOptions::progress unset).
class NoProgress final : public SweepProgress {
 public:
  void sweep_started(const SweepStart&) override {}
  void job_started(std::size_t, const JobStart&) override {}
  void job_checked(std::size_t, const RunProgress&) override {}
  void job_restarted(std::size_t, const std::string&) override {}
  void job_ended(std::size_t, db::JobState, const db::Attempt&) override {}
  void job_paused(std::size_t, std::int64_t) override {}
  void job_lost(std::size_t) override {}
  void job_abandoned(std::size_t) override {}
  void tick() override {}
  void sweep_ended() override {}
};

struct Context {
  const Study& study;
  const RunOptions& opt;
  Writer& writer;
  SweepProgress& progress;
  std::int64_t study_id;
  std::string owner;
  double lease_s;
  db::BuildInfo build;
  std::map<std::string, const Job*> by_id;
  StorageHealth& storage;
  // The keys that vary among the study's jobs, in their order: how a job
  // that joined the study after this run read its file is described.
  std::vector<std::string> varying_keys{};
  std::atomic<std::size_t> ran_joined_later{0};  // such jobs this run claimed
};

// A database write that did not happen for a reason of the storage, not of the job.
struct StorageFault : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Run fn on the writer; a DbError stops the sweep as a storage fault.
template <class F>
auto store(Context& cx, F&& fn) {
  try {
    return cx.writer.call(std::forward<F>(fn)).get();
  } catch (const db::DbError& e) {
    {
      std::lock_guard<std::mutex> l(cx.storage.error_mutex);
      if (cx.storage.error.empty()) {
        cx.storage.error = e.what();
        cx.storage.busy = dynamic_cast<const db::DbBusy*>(&e) != nullptr;
      }
    }
    cx.storage.failed = true;
    throw StorageFault(e.what());
  }
}

// How a job left its worker: it ended (f holds what to write), was paused or
// lost (written, or not ours), or the storage failed.
enum class Exit { ended, paused, lost, abandoned };

// One claimed job on one worker: restore or start, run with checkpoints,
// and hand the end to the writer.
class JobRun {
 public:
  JobRun(Context& cx, std::size_t worker, const db::Claim& claim)
      : cx_(cx), worker_(worker), claim_(claim), t0_(clock_type::now()) {}

  void operator()() {
    announce();
    Exit exit = Exit::abandoned;
    try {
      exit = run();
    } catch (const StorageFault&) {
      exit = Exit::abandoned;  // not the job's fault: it stays resumable
    } catch (const std::exception& e) {
      exit = record_failure(e.what());
    }
    switch (exit) {
      case Exit::ended: cx_.progress.job_ended(worker_, db::job_state_after(f_.attempt.status), f_.attempt); break;
      case Exit::paused: cx_.progress.job_paused(worker_, paused_at_); break;
      case Exit::lost: cx_.progress.job_lost(worker_); break;
      case Exit::abandoned: cx_.progress.job_abandoned(worker_); break;
    }
  }

 private:
  double elapsed() const { return std::chrono::duration<double>(clock_type::now() - t0_).count(); }

  void announce() {
    auto it = cx_.by_id.find(claim_.job_id);
    JobStart j;
    j.job_id = claim_.job_id;
    if (it != cx_.by_id.end()) {
      j.label = describe(it->second->varying);
      j.estimated_cost = study::estimated_cost(it->second->params);
    } else {
      // A job another run of an edited copy of the study file added to the
      // database after this run read it: described from its stored parameters.
      nlohmann::json varying = nlohmann::json::object();
      for (const auto& k : cx_.varying_keys)
        if (claim_.params.contains(k)) varying[k] = claim_.params[k];
      j.label = describe(varying) + " (joined the study later)";
      j.joined_later = true;
      try {
        j.estimated_cost = study::estimated_cost(params_from_json(claim_.params));
      } catch (const std::exception&) {
        // (its run reports bad parameters; the ETA counts it by number)
      }
      ++cx_.ran_joined_later;
    }
    j.start_step = claim_.checkpoint ? claim_.start_step : 0;
    j.ke_stop = claim_.params.value("ke_stop", 0.0);
    cx_.progress.job_started(worker_, j);
  }

  // A checkpoint that does not restore (corrupt, truncated, another
  // version) costs the work since step 0, not the job: start over, and say so.
  Simulation start(const SimParams& p) {
    if (claim_.checkpoint) {
      try {
        return Simulation::restore(p, *claim_.checkpoint);
      } catch (const CheckpointError& e) {
        restarted_ = std::string("checkpoint rejected (") + e.what() + "): restarted from step 0";
        start_step_ = 0;
        f_.attempt.start_step = 0;
        cx_.progress.job_restarted(worker_, restarted_);
      }
    }
    return Simulation(p);
  }

  // At each KE check: keep its history row if the history keeps it (and
  // the last one, for the end), show it, stop on a signal or a storage
  // fault, checkpoint when due: the checkpoint, the history rows since the
  // last one and the job's progress in the database.
  bool on_check(const Simulation& sim, const RunProgress& pr) {
    if (history_keeps(pr.step / every_)) rows_.push_back(pr.thermo);
    trend_.add(pr);
    progress_ = {pr.step, pr.ke_per_grain, pr.ke_stop, pr.steps_per_second,
                 trend_.eta_s(pr.ke_per_grain, pr.ke_stop, pr.steps_per_second)};
    cx_.progress.job_checked(worker_, pr);
    if (stop_signal() != 0 || cx_.storage.failed) return false;
    const auto now = clock_type::now();
    if (std::chrono::duration<double>(now - last_checkpoint_).count() < cx_.opt.checkpoint_every) {
      // Progress on a cadence of its own, from the first check: `status` sees
      // a starting job within seconds, not at its first checkpoint. (Only the
      // progress row: the history rows go with the checkpoint.)
      if (cx_.opt.progress_every > 0 &&
          (!progress_written_ || std::chrono::duration<double>(now - last_progress_).count() >= cx_.opt.progress_every)) {
        lost_ = !store(cx_, [&](db::Database& d) { return db::record_progress(d, claim_.job_id, cx_.owner, {}, progress_); });
        progress_written_ = true;
        last_progress_ = now;
        return !lost_;
      }
      return true;
    }
    const std::string blob = sim.checkpoint();
    const bool ours = store(cx_, [&](db::Database& d) {
      return db::record_progress(d, claim_.job_id, cx_.owner, rows_, progress_) &&
             db::save_checkpoint(d, claim_.job_id, cx_.owner, sim.steps(), blob, cx_.lease_s);
    });
    rows_.clear();
    last_checkpoint_ = clock_type::now();
    lost_ = !ours;
    return ours;
  }

  // The rows still to write, with the job's last state (its final check) at the end.
  std::vector<Thermo> rows_with(const Thermo& last) const {
    std::vector<Thermo> rows = rows_;
    if (rows.empty() || rows.back().step != last.step) rows.push_back(last);
    return rows;
  }

  Exit run() {
    start_step_ = claim_.start_step;
    const SimParams p = params_from_json(claim_.params);
    every_ = std::max<std::int64_t>(p.ke_check_every, 1);
    Simulation sim = start(p);
    last_checkpoint_ = clock_type::now();
    RunControl control;
    control.on_check = [&](const RunProgress& pr) { return on_check(sim, pr); };
    const RunResult r = sim.run(control);
    f_.attempt.status = r.status;
    f_.attempt.reason = restarted_.empty() ? r.reason : r.reason.empty() ? restarted_ : restarted_ + "; " + r.reason;
    f_.attempt.steps = r.steps;
    f_.attempt.wall_s = elapsed();
    f_.attempt.particle_steps_per_s =
        f_.attempt.wall_s > 0 ? static_cast<double>(r.steps - start_step_) *
                                    static_cast<double>(sim.state().n_mobile) / f_.attempt.wall_s
                              : 0.0;
    // The storage failed elsewhere: write nothing more. The job stays as the
    // database has it (running, for an owner that is about to exit), and the
    // next run resumes it from its last checkpoint.
    if (r.status == RunStatus::interrupted && cx_.storage.failed) return Exit::abandoned;
    if (r.status == RunStatus::interrupted) return lost_ ? Exit::lost : pause(sim);
    return finish(sim, r);
  }

  // Stopped by a signal: keep the work, give the job back.
  Exit pause(const Simulation& sim) {
    const std::string blob = sim.checkpoint();
    const bool ours = store(cx_, [&](db::Database& d) {
      f_.attempt.reason = "stopped by signal " + std::to_string(stop_signal());
      return db::record_progress(d, claim_.job_id, cx_.owner, rows_, progress_) &&
             db::save_checkpoint(d, claim_.job_id, cx_.owner, sim.steps(), blob, cx_.lease_s) &&
             db::release_job(d, claim_, cx_.owner, f_.attempt);
    });
    paused_at_ = sim.steps();
    return ours ? Exit::paused : Exit::lost;
  }

  Exit finish(const Simulation& sim, const RunResult& r) {
    f_.total_wall_s = r.wall_s;
    f_.ke_per_grain = r.ke_per_grain;
    f_.dt = sim.dt();
    f_.gamma_n = sim.gamma_n();
    // A stalled job, and a flow that did not arrest, is measured and kept
    // too: its final state is the finding.
    if (r.status == RunStatus::converged || r.status == RunStatus::stalled || r.status == RunStatus::did_not_arrest) {
      f_.measurements = measure(sim);
      f_.final_state = &sim.state();
    }
    // Below ke_stop is done only if what settled is a packing.
    if (r.status == RunStatus::converged)
      if (std::string why = not_a_packing(*f_.measurements); !why.empty()) {
        f_.attempt.status = RunStatus::failed;
        f_.attempt.reason = why;
        f_.measurements.reset();
        f_.final_state = nullptr;
      }
    f_.final_checkpoint = sim.checkpoint();
    f_.history = rows_with(sim.thermo());
    // False: our lease ran out (this process was stopped) and another took
    // the job over; its holder writes the results, not us.
    const bool ours = store(cx_, [&](db::Database& d) { return db::finish_job(d, claim_, cx_.owner, f_); });
    return ours ? Exit::ended : Exit::lost;
  }

  // An error of the job itself (bad parameters, a numerical blow-up): it fails.
  Exit record_failure(const std::string& why) {
    f_ = db::Finished{};
    f_.attempt.status = RunStatus::failed;
    f_.attempt.reason = why;
    f_.attempt.wall_s = elapsed();
    f_.attempt.steps = claim_.start_step;
    try {
      const bool ours = store(cx_, [&](db::Database& d) { return db::finish_job(d, claim_, cx_.owner, f_); });
      return ours ? Exit::ended : Exit::lost;
    } catch (const StorageFault&) {
      return Exit::abandoned;
    }
  }

  Context& cx_;
  std::size_t worker_;
  const db::Claim& claim_;
  clock_type::time_point t0_, last_checkpoint_{}, last_progress_{};
  bool progress_written_ = false;
  db::Finished f_;
  std::vector<Thermo> rows_;  // history rows not yet written
  KeTrend trend_;
  db::JobProgress progress_;
  std::int64_t every_ = 1;
  std::string restarted_;
  std::int64_t start_step_ = 0, paused_at_ = 0;
  bool lost_ = false;
};

void worker(Context& cx, std::size_t worker_index) {
  while (stop_signal() == 0 && !cx.storage.failed) {
    std::optional<db::Claim> claim;
    try {
      claim = store(cx, [&](db::Database& d) {
        return db::claim_next(d, cx.study_id, cx.owner, cx.lease_s, cx.build, cx.opt.take_over_running);
      });
    } catch (const StorageFault&) {
      return;
    }
    if (!claim) return;
    JobRun(cx, worker_index, *claim)();
  }
}

}  // namespace

namespace {
// Parameter sets as "mu=0.2 seed=3": the keys whose values differ among
// them (with one set, the keys off their defaults); ten, then a count.
std::string parameter_sets(const std::vector<nlohmann::json>& sets, const std::vector<nlohmann::json>& among) {
  std::vector<std::string> keys;
  if (among.size() > 1) {
    for (const auto& [k, v] : among.front().items())
      if (std::any_of(among.begin(), among.end(), [&](const nlohmann::json& p) { return p.value(k, nlohmann::json()) != v; }))
        keys.push_back(k);
  } else if (!among.empty()) {
    const nlohmann::json defaults = params_to_json(SimParams{});
    for (const auto& [k, v] : among.front().items())
      if (defaults.value(k, nlohmann::json()) != v) keys.push_back(k);
  }
  std::string s;
  for (std::size_t i = 0; i < sets.size() && i < 10; ++i) {
    std::string one;
    for (const auto& k : keys) {
      const nlohmann::json v = sets[i].value(k, nlohmann::json());
      char b[32];
      if (v.is_number()) std::snprintf(b, sizeof b, "%g", v.get<double>());
      one += (one.empty() ? "" : " ") + k + "=" + (v.is_number() ? std::string(b) : v.is_string() ? v.get<std::string>() : v.dump());
    }
    s += (i ? "; " : "") + (one.empty() ? std::string("(base parameters)") : one);
  }
  if (sets.size() > 10) s += "; and " + std::to_string(sets.size() - 10) + " more";
  return s;
}
}  // namespace

std::string describe_change(const std::string& study, const db::MembershipChange& c) {
  if (!c.existed || (c.joined == 0 && c.left == 0)) return "";
  std::string s = "study " + study + " changed since its last run: ";
  if (c.left > 0) s += common::count_of(c.left, "job") + " left it (kept in study_jobs_left; `granstudy gc` removes jobs of no study)";
  if (c.left > 0 && c.joined > 0) s += ", ";
  if (c.joined > c.back) s += std::to_string(c.joined - c.back) + " new";
  if (c.joined > c.back && c.back > 0) s += ", ";
  if (c.back > 0)
    s += common::count_of(c.back, "job") + " back in it (the database holds " + (c.back == 1 ? "it" : "them") +
         " already, as " + (c.back == 1 ? "it" : "they") + " ended)";
  if (c.continued > 0)
    s += " (" + std::to_string(c.continued) + " of them " + (c.continued == 1 ? "continues" : "continue") +
         " an earlier job that ran out of steps, from its final state)";
  std::vector<nlohmann::json> all = c.left_params;
  all.insert(all.end(), c.joined_params.begin(), c.joined_params.end());
  if (!c.left_params.empty()) s += "\n  left: " + parameter_sets(c.left_params, all);
  if (!c.joined_params.empty()) s += "\n  joined: " + parameter_sets(c.joined_params, all);
  return s;
}

namespace {

std::string shard_label(const RunOptions& opt) {
  if (!opt.shard) return "";
  return " shard " + std::to_string(opt.shard->index) + "/" + std::to_string(opt.shard->count);
}

int dry_run(const Study& study, const RunOptions& opt) {
  std::unordered_map<std::string, db::JobState> state;
  std::map<std::string, std::int64_t> from;  // jobs that go on from a step > 0
  std::string changed;
  if (std::filesystem::exists(opt.db_path)) {
    db::Database d(opt.db_path, db::OpenMode::read_only);
    std::vector<std::string> ids;
    std::vector<db::JobRecord> records;
    for (const auto& j : study.jobs) ids.push_back(j.id), records.push_back({j.id, j.params});
    for (auto& [id, s] : db::states_of(d, ids)) state[id] = s;
    from = db::continues_from(d, records);
    if (!opt.shard) changed = describe_change(study.name, db::membership_change(d, study.name, records));
    if (const std::string other = db::describe_other_arithmetic(db::checkpoints_of_other_arithmetic(d, ids));
        !other.empty())
      changed += (changed.empty() ? "" : "\n") + other;
  }
  if (!changed.empty()) std::fprintf(opt.out, "%s\n", changed.c_str());
  std::size_t would = 0;
  std::fprintf(opt.out, "study %s%s: %s (database %s)\n", study.name.c_str(), shard_label(opt).c_str(),
               common::count_of(study.jobs.size(), "job").c_str(), opt.db_path.c_str());
  for (const auto& j : study.jobs) {
    const auto it = state.find(j.id);
    const bool known = it != state.end();
    const db::JobState s = known ? it->second : db::JobState::pending;
    const bool runs = !db::has_ended(s) || (s == db::JobState::failed && opt.retry_failed) ||
                      (s == db::JobState::stalled && opt.retry_stalled);
    would += runs;
    const auto on = from.find(j.id);
    const std::string action = !runs                ? "skip"
                               : on != from.end() ? "would continue from step " + std::to_string(on->second)
                                                  : "would run";
    std::fprintf(opt.out, "  %s  %-11s %-9s %s\n", j.id.c_str(), known ? std::string(to_string(s)).c_str() : "new",
                 action.c_str(), describe(j.varying).c_str());
  }
  std::fprintf(opt.out, "%zu of %s would run\n", would, common::count_of(study.jobs.size(), "job").c_str());
  return 0;
}

db::StateCounts count_states(Context& cx, const std::vector<std::string>& ids) {
  db::StateCounts c;
  for (const auto& [id, s] : store(cx, [&](db::Database& d) { return db::states_of(d, ids); })) c.add(s);
  return c;
}

// The workers in a oneTBB arena; this thread draws the progress and keeps
// the leases of running jobs alive until they are done.
void run_workers(Context& cx, int jobs) {
  install_stop_handlers();
  std::atomic<bool> finished{false};
  std::thread pool([&] {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(jobs) + 1);
    tbb::task_arena arena(jobs);
    arena.execute([&] {
      tbb::task_group g;
      for (int w = 0; w < jobs; ++w) g.run([&cx, w] { worker(cx, static_cast<std::size_t>(w)); });
      g.wait();
    });
    finished = true;
  });
  auto last_renew = clock_type::now();
  while (!finished) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    cx.progress.tick();
    if (!cx.storage.failed && std::chrono::duration<double>(clock_type::now() - last_renew).count() > cx.lease_s / 3) {
      try {
        store(cx, [&](db::Database& d) { db::renew_leases(d, cx.owner, cx.lease_s); });
      } catch (const StorageFault&) {
        // recorded in cx: the workers stop at their next check
      }
      last_renew = clock_type::now();
    }
  }
  pool.join();
  cx.progress.sweep_ended();
  restore_default_handlers();
}

// The storage failed: nothing more is written. The jobs this process held
// stay running for an owner that is gone once it exits, so the next run (with
// space freed, or the file moved) resumes them from their last checkpoints.
int report_storage_fault(const Context& cx) {
  const char* what = cx.storage.busy
                         ? "the database was busy (another process held a lock on it for 30 s); "
                           "no job was marked failed for it, run again to resume"
                         : "the database could not be written; no job was marked failed for it, "
                           "run again once the storage is fixed to resume";
  std::fprintf(cx.opt.out, "study %s%s: stopped: %s\n", cx.study.name.c_str(), shard_label(cx.opt).c_str(), what);
  std::fprintf(stderr, "granstudy: error: %s\n", cx.storage.error.c_str());
  return 1;
}

// The summary line, and the exit status (runner.hpp).
// `jobs`: the study's jobs in the database now (its file's, and any that
// another run of an edited copy added meanwhile), whose states `c` counts.
int report_end(const Context& cx, const db::StateCounts& c, int sig, std::size_t jobs) {
  using db::JobState;
  std::fprintf(cx.opt.out, "study %s%s: %s: %zu done, ", cx.study.name.c_str(), shard_label(cx.opt).c_str(),
               common::count_of(jobs, "job").c_str(), c[JobState::done]);
  if (c[JobState::stalled] > 0) std::fprintf(cx.opt.out, "%zu stalled, ", c[JobState::stalled]);
  if (c[JobState::did_not_arrest] > 0) std::fprintf(cx.opt.out, "%zu did not arrest, ", c[JobState::did_not_arrest]);
  // A job the database no longer holds (another process's forget and gc) is
  // not "not finished": it is said apart.
  const std::size_t gone = jobs > c.total() ? jobs - c.total() : 0;
  std::fprintf(cx.opt.out, "%zu failed, %zu not finished", c[JobState::failed], c.total() - c.ended());
  if (c[JobState::running] > 0) std::fprintf(cx.opt.out, " (%zu running in another process)", c[JobState::running]);
  if (gone > 0)
    std::fprintf(cx.opt.out, ", %s removed from the database meanwhile (another process forgot the study and ran gc)",
                 common::count_of(gone, "job").c_str());
  std::fprintf(cx.opt.out, "\n");
  if (jobs > cx.study.jobs.size())
    std::fprintf(cx.opt.out,
                 "(%zu of them joined the study in the database after this run read %s: another run of an edited "
                 "copy added them; this run ran %zu of them)\n",
                 jobs - cx.study.jobs.size(), cx.study.file.c_str(), cx.ran_joined_later.load());
  if (sig != 0 && c.ended() < jobs) {
    std::fprintf(cx.opt.out, "stopped by signal %d: running jobs were checkpointed; run again to resume\n", sig);
    return 128 + sig;
  }
  if (c[JobState::stalled] > 0)
    std::fprintf(cx.opt.out, "stalled jobs ended without reaching ke_stop (their KE stopped falling): "
                             "`granstudy status` says why; figures leave them out\n");
  if (c[JobState::did_not_arrest] > 0)
    std::fprintf(cx.opt.out, "jobs that did not arrest still flowed at their arrest angle when their KE stopped "
                             "falling: measured and kept (a finding, not an error); `granstudy status` says more\n");
  if (c[JobState::failed] > 0)
    std::fprintf(cx.opt.out,
                 "failed jobs run again from step 0 with --retry-failed; one that ran out of steps (not_converged) "
                 "goes on from its final state instead when its study raises max_steps; `granstudy status` lists "
                 "them\n");
  return c[JobState::done] + c[JobState::stalled] + c[JobState::did_not_arrest] == jobs ? 0 : 1;
}

}  // namespace

// How many of the study's last ended jobs the sweep's first ETA averages
// (its latest jobs are likeliest to cost what the remaining ones will).
constexpr std::size_t kRecentWalls = 4;

int run_study(const Study& whole_study, const RunOptions& opt) {
  // (A shard is a copy; the whole study is used as it is.)
  std::optional<Study> shard_study;
  if (opt.shard) shard_study = study::select_shard(whole_study, *opt.shard);
  const Study& study = shard_study ? *shard_study : whole_study;
  if (opt.dry_run) return dry_run(study, opt);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, opt.jobs > 0 ? opt.jobs : hw);

  auto writer = std::make_unique<Writer>(opt.db_path, opt.journal);
  std::vector<db::JobRecord> records;
  records.reserve(study.jobs.size());
  for (const auto& j : study.jobs) records.push_back({j.id, j.params});
  // A file-size limit (ulimit -f) is a storage fault like a full disk: the
  // write fails (EFBIG) instead of the process dying of SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  struct SigxfszDefault {
    ~SigxfszDefault() { std::signal(SIGXFSZ, SIG_DFL); }
  } sigxfsz_default;
  SweepStart start;
  std::vector<db::RecentJob> recent;
  std::int64_t study_id = 0;
  std::string other_arithmetic;  // checkpoints this binary will not continue
  try {
    study_id = writer->call([&](db::Database& d) {
                       const std::int64_t id = db::register_study(d, {study.name, study.title, study.spec}, records,
                                                                   !opt.shard.has_value(), &start.change);
                       if (opt.retry_failed || opt.retry_stalled)
                         start.retried = db::retry_ended_jobs(d, id, opt.retry_failed, opt.retry_stalled);
                       std::vector<std::string> ids;
                       for (const auto& r : records) ids.push_back(r.job_id);
                       other_arithmetic = db::describe_other_arithmetic(db::checkpoints_of_other_arithmetic(d, ids));
                       recent = db::recent_job_walls(d, id, kRecentWalls);
                       return id;
                     }).get();
  } catch (const db::DbError& e) {
    std::fprintf(stderr, "granstudy: error: %s (nothing was run)\n", e.what());
    return 1;
  }
  if (!other_arithmetic.empty()) std::fprintf(opt.out, "%s\n", other_arithmetic.c_str());

  NoProgress silent;
  StorageHealth storage;
  Context cx{study, opt, *writer, opt.progress ? *opt.progress : silent, study_id, db::make_owner_id(),
             std::max(30.0, 2.0 * opt.checkpoint_every + 30.0), db::this_build(), {}, storage};
  for (const auto& j : study.jobs) {
    cx.by_id[j.id] = &j;
    for (const auto& [k, v] : j.varying.items())
      if (std::find(cx.varying_keys.begin(), cx.varying_keys.end(), k) == cx.varying_keys.end())
        cx.varying_keys.push_back(k);
  }
  std::vector<std::string> ids;
  for (const auto& j : study.jobs) ids.push_back(j.id);
  try {
    start.study = study.name + shard_label(opt);
    start.jobs = study.jobs.size();
    // The ETA's costs (SweepStart::cost_to_go): the jobs still to end, and
    // the recent ones of this study file (a job no longer in it counts 0).
    const auto states = store(cx, [&](db::Database& d) { return db::states_of(d, ids); });
    for (const auto& [id, s] : states) {
      start.states.add(s);
      if (!db::has_ended(s)) start.cost_to_go += study::estimated_cost(cx.by_id.at(id)->params);
    }
    for (const auto& r : recent) {
      start.recent_walls.push_back(r.wall_s);
      const auto it = cx.by_id.find(r.job_id);
      start.recent_costs.push_back(it != cx.by_id.end() ? study::estimated_cost(it->second->params) : 0.0);
    }
    start.retried_what = opt.retry_failed && opt.retry_stalled ? "failed or stalled"
                         : opt.retry_failed                    ? "failed"
                                                               : "stalled";
    start.concurrency = jobs;
    start.db_path = opt.db_path;
    cx.progress.sweep_started(start);
  } catch (const StorageFault& e) {
    std::fprintf(stderr, "granstudy: error: %s (nothing was run)\n", e.what());
    return 1;
  }

  run_workers(cx, jobs);
  if (cx.storage.failed) {
    writer.reset();
    return report_storage_fault(cx);
  }
  db::StateCounts end;
  std::size_t jobs_now = ids.size();
  try {
    // The study as the database holds it now: this run claims jobs that
    // joined it meanwhile too (db::claim_next), and says so.
    if (!opt.shard) {
      const auto now = store(cx, [&](db::Database& d) { return db::study_job_ids(d, study_id); });
      for (const auto& id : now)
        if (!cx.by_id.contains(id)) ids.push_back(id);
      jobs_now = ids.size();
    }
    end = count_states(cx, ids);
  } catch (const StorageFault& e) {
    std::fprintf(stderr, "granstudy: error: %s\n", e.what());
    return 1;
  }
  writer.reset();  // every transaction committed and the file closed before the caller acts (e.g. requeues)
  return report_end(cx, end, stop_signal(), jobs_now);
}

}  // namespace granstudy::runner
