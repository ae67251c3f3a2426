// One claimed job on one worker: restore or start, run with checkpoints and live
// progress, hand the end to the writer (docs/architecture.md "A job's life").
#include "runner/context.hpp"

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <limits>
#include <map>
#include <unordered_map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>

#include "engine/checkpoint.hpp"
#include "engine/measure.hpp"
#include "engine/simulation.hpp"
#include "runner/ke_trend.hpp"
#include "runner/signals.hpp"

namespace granstudy::runner {

using study::Job;
using study::Study;

using clock_type = std::chrono::steady_clock;

namespace {

// The CPU seconds this thread has used (POSIX's per-thread clock): a job's
// cost free of what other processes took from its core.
double thread_cpu_seconds() {
  timespec ts{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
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
    cpu0_ = thread_cpu_seconds();  // (this thread runs the whole attempt: the engine is single-threaded)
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
  double cpu_elapsed() const { return thread_cpu_seconds() - cpu0_; }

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
      for (const auto& [k, v] : cx_.study.fixed.items())
        if (claim_.params.contains(k) && claim_.params[k] != v) varying[k] = claim_.params[k];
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
    j.seed_siblings_steps = claim_.seed_siblings_steps;
    j.expected_wall_s = lower_median(claim_.seed_siblings_wall_s);
    trend_.expect_steps(claim_.seed_siblings_steps);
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
                 trend_.eta_s(pr.step, pr.ke_per_grain, pr.ke_stop, pr.steps_per_second)};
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
    f_.attempt.cpu_s = cpu_elapsed();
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
    f_.attempt.cpu_s = cpu_elapsed();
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
  double cpu0_ = 0.0;  // thread_cpu_seconds() when the attempt began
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


}  // namespace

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

}  // namespace granstudy::runner
