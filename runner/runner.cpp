#include "runner/runner.hpp"

#include <unistd.h>

#include <oneapi/tbb/global_control.h>
#include <oneapi/tbb/task_arena.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <deque>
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
#include "runner/signals.hpp"
#include "runner/writer.hpp"

namespace granstudy::runner {

using study::Job;
using study::Study;

using clock_type = std::chrono::steady_clock;

std::string default_db_path() {
  if (const char* env = std::getenv("GRANSTUDY_DB"); env && *env) return env;
  return "granstudy.db";
}

namespace {

std::string describe(const nlohmann::json& varying) {
  std::string s;
  for (const auto& [k, v] : varying.items()) {
    if (!s.empty()) s += " ";
    s += k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
  }
  return s.empty() ? "(base parameters)" : s;
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0fm", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1fh", s / 3600);
  return buf;
}

// What a worker shows about its job.
struct Slot {
  bool active = false;
  std::string job_id, label;
  std::int64_t step = 0;
  double ke = 0, ke_stop = 0, steps_per_s = 0;
  double eta_s = NAN;
  std::deque<std::pair<double, double>> history;  // (step, log KE) of recent checks
};

// ETA guess: extrapolate log KE linearly in steps to log ke_stop over the
// recent checks. KE falls roughly exponentially once the pile is dense.
double eta_guess(const Slot& s) {
  if (s.history.size() < 5 || s.steps_per_s <= 0) return NAN;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, y] : s.history) {
    n += 1; sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  const double den = n * sxx - sx * sx;
  if (den <= 0) return NAN;
  const double slope = (n * sxy - sx * sy) / den;
  if (slope >= 0) return NAN;
  const double steps = (std::log(s.ke) - std::log(s.ke_stop)) / -slope;
  return steps / s.steps_per_s;
}

class Board {
 public:
  Board(std::size_t slots, std::FILE* out, bool quiet)
      : slots_(slots), out_(out), quiet_(quiet), tty_(isatty(fileno(out)) != 0) {}
  Slot& slot(std::size_t i) { return slots_[i]; }
  std::mutex& mutex() { return mu_; }
  void set_totals(std::size_t total, std::size_t done, std::size_t stalled, std::size_t failed) {
    std::lock_guard<std::mutex> l(mu_);
    total_ = total; done_ = done; stalled_ = stalled; failed_ = failed;
  }
  void job_ended(const std::string& state, double wall) {
    std::lock_guard<std::mutex> l(mu_);
    (state == "done" ? done_ : state == "stalled" ? stalled_ : failed_) += 1;
    finished_wall_ += wall;
    ++finished_here_;
  }
  void message(const std::string& line) {
    std::lock_guard<std::mutex> l(mu_);
    if (quiet_) return;
    clear_locked();
    std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
  }
  // Redraw (terminal) or print a plain status block (log) at a modest cadence.
  void tick(std::size_t concurrency, bool force = false) {
    std::lock_guard<std::mutex> l(mu_);
    if (quiet_) return;
    const auto now = clock_type::now();
    const double every = tty_ ? 0.5 : 30.0;
    if (!force && std::chrono::duration<double>(now - last_).count() < every) return;
    last_ = now;
    std::vector<std::string> lines;
    for (const auto& s : slots_)
      if (s.active) {
        // The label whole (cut to a width, "kn=63246000.0" read as "kn=632").
        // Before a job's first KE check there is no KE or rate to show yet.
        char ke[16] = "   -    ", rate[16] = "     -";
        if (s.steps_per_s > 0) {
          std::snprintf(ke, sizeof ke, "%.2e", s.ke);
          std::snprintf(rate, sizeof rate, "%6.0f", s.steps_per_s);
        }
        char buf[512];
        std::snprintf(buf, sizeof buf, "  %s  %-34s step %-9lld KE/grain %s -> %.0e  %s steps/s  ETA ~%s",
                      s.job_id.substr(0, 8).c_str(), s.label.c_str(), static_cast<long long>(s.step), ke,
                      s.ke_stop, rate, duration(s.eta_s).c_str());
        lines.push_back(buf);
      }
    const std::size_t ended = done_ + stalled_ + failed_;
    const std::size_t remaining = total_ > ended ? total_ - ended : 0;
    double eta_all = NAN;
    if (finished_here_ > 0 && concurrency > 0)
      eta_all = finished_wall_ / static_cast<double>(finished_here_) * static_cast<double>(remaining) /
                static_cast<double>(std::min(concurrency, std::max<std::size_t>(remaining, 1)));
    char stalled[40] = "";
    if (stalled_ > 0) std::snprintf(stalled, sizeof stalled, "%zu stalled, ", stalled_);
    char head[240];
    std::snprintf(head, sizeof head, "jobs: %zu done, %s%zu failed, %zu to go of %zu  (ETA ~%s)", done_, stalled,
                  failed_, remaining, total_, duration(eta_all).c_str());
    clear_locked();
    std::fprintf(out_, "%s\n", head);
    for (const auto& line : lines) std::fprintf(out_, "%s\n", line.c_str());
    std::fflush(out_);
    drawn_ = tty_ ? lines.size() + 1 : 0;
  }
  void finish() {
    std::lock_guard<std::mutex> l(mu_);
    drawn_ = 0;
  }

 private:
  void clear_locked() {
    if (!tty_ || drawn_ == 0) return;
    for (std::size_t i = 0; i < drawn_; ++i) std::fprintf(out_, "\033[1A\033[2K");
    drawn_ = 0;
  }
  std::vector<Slot> slots_;
  std::FILE* out_;
  bool quiet_, tty_;
  std::mutex mu_;
  clock_type::time_point last_{};
  std::size_t drawn_ = 0;
  std::size_t total_ = 0, done_ = 0, stalled_ = 0, failed_ = 0, finished_here_ = 0;
  double finished_wall_ = 0.0;
};

// The first storage error (disk full, I/O error, read-only file): every
// worker stops, no job is marked failed for it, the process exits 1.
struct StorageHealth {
  std::atomic<bool> failed{false};
  std::mutex mu;
  std::string error;
  bool busy = false;  // the first error was a lock held past the busy timeout, not broken storage
};

struct Context {
  const Study& study;
  const RunOptions& opt;
  Writer& writer;
  Board& board;
  std::int64_t study_id;
  std::string owner;
  double lease_s;
  db::BuildInfo build;
  std::map<std::string, const Job*> by_id;
  StorageHealth& storage;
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
      std::lock_guard<std::mutex> l(cx.storage.mu);
      if (cx.storage.error.empty()) {
        cx.storage.error = e.what();
        cx.storage.busy = dynamic_cast<const db::DbBusy*>(&e) != nullptr;
      }
    }
    cx.storage.failed = true;
    throw StorageFault(e.what());
  }
}

void run_one(Context& cx, std::size_t slot_index, const db::Claim& claim) {
  const auto t0 = clock_type::now();
  auto it = cx.by_id.find(claim.job_id);
  const std::string label = it != cx.by_id.end() ? describe(it->second->varying) : claim.job_id;
  {
    std::lock_guard<std::mutex> l(cx.board.mutex());
    Slot& s = cx.board.slot(slot_index);
    s = Slot{};
    s.active = true;
    s.job_id = claim.job_id;
    s.label = label;
    s.step = claim.start_step;
    s.ke_stop = claim.params.value("ke_stop", 0.0);
  }
  cx.board.message("start  " + claim.job_id + "  " + label +
                   (claim.checkpoint ? "  (resuming at step " + std::to_string(claim.start_step) + ")" : ""));
  auto elapsed = [&] { return std::chrono::duration<double>(clock_type::now() - t0).count(); };
  db::Finished f;
  bool released = false, lost = false;
  try {
    const SimParams p = params_from_json(claim.params);
    // A checkpoint that does not restore (corrupt, truncated, another
    // version) costs the work since step 0, not the job: start over, and say so.
    std::string restarted;
    std::int64_t start_step = claim.start_step;
    const auto start = [&]() -> Simulation {
      if (claim.checkpoint) {
        try {
          return Simulation::restore(p, *claim.checkpoint);
        } catch (const CheckpointError& e) {
          restarted = std::string("checkpoint rejected (") + e.what() + "): restarted from step 0";
          start_step = 0;
          f.attempt.start_step = 0;
          cx.board.message("restart " + claim.job_id + ": " + restarted);
        }
      }
      return Simulation(p);
    };
    Simulation sim = start();
    auto last_ckpt = clock_type::now();
    RunControl control;
    control.on_check = [&](const RunProgress& pr) {
      {
        std::lock_guard<std::mutex> l(cx.board.mutex());
        Slot& s = cx.board.slot(slot_index);
        s.step = pr.step;
        s.ke = pr.ke_per_grain;
        s.ke_stop = pr.ke_stop;
        s.steps_per_s = pr.steps_per_second;
        if (pr.ke_per_grain > 0) s.history.emplace_back(static_cast<double>(pr.step), std::log(pr.ke_per_grain));
        while (s.history.size() > 50) s.history.pop_front();
        s.eta_s = eta_guess(s);
      }
      if (stop_signal() != 0 || cx.storage.failed) return false;
      if (std::chrono::duration<double>(clock_type::now() - last_ckpt).count() >= cx.opt.checkpoint_every) {
        const std::string blob = sim.checkpoint();
        const bool ours = store(cx, [&](db::Database& d) {
          return db::save_checkpoint(d, claim.job_id, cx.owner, sim.steps(), blob, cx.lease_s);
        });
        last_ckpt = clock_type::now();
        if (!ours) {
          lost = true;
          return false;
        }
      }
      return true;
    };
    const RunResult r = sim.run(control);
    f.attempt.status = std::string(to_string(r.status));
    f.attempt.reason = restarted.empty() ? r.reason : r.reason.empty() ? restarted : restarted + "; " + r.reason;
    f.attempt.steps = r.steps;
    f.attempt.wall_s = elapsed();
    f.attempt.particle_steps_per_s =
        f.attempt.wall_s > 0
            ? static_cast<double>(r.steps - start_step) * static_cast<double>(sim.state().n_mobile) / f.attempt.wall_s
            : 0.0;
    if (r.status == RunStatus::interrupted && cx.storage.failed) {
      // The storage failed elsewhere: write nothing more. The job stays as
      // the database has it (running, for an owner that is about to exit),
      // and the next run resumes it from its last checkpoint.
      released = true;
    } else if (r.status == RunStatus::interrupted) {
      if (!lost) {
        // Stopped by a signal: keep the work, give the job back.
        const std::string blob = sim.checkpoint();
        lost = !store(cx, [&](db::Database& d) {
          f.attempt.reason = "stopped by signal " + std::to_string(stop_signal());
          return db::save_checkpoint(d, claim.job_id, cx.owner, sim.steps(), blob, cx.lease_s) &&
                 db::release_job(d, claim, cx.owner, f.attempt);
        });
        if (!lost)
          cx.board.message("paused " + claim.job_id + " at step " + std::to_string(sim.steps()) + " (checkpointed)");
      }
      if (lost) cx.board.message("lost   " + claim.job_id + ": another process holds it now; wrote nothing");
      released = true;
    } else {
      f.total_wall_s = r.wall_s;
      f.ke_per_grain = r.ke_per_grain;
      f.dt = sim.dt();
      f.gamma_n = sim.gamma_n();
      // A stalled job is measured and kept too: its final state is the finding.
      if (r.status == RunStatus::converged || r.status == RunStatus::stalled) {
        f.measurements = measure(sim);
        f.final_state = &sim.state();
      }
      // Below ke_stop is done only if what settled is a packing.
      if (r.status == RunStatus::converged)
        if (std::string why = not_a_packing(*f.measurements); !why.empty()) {
          f.attempt.status = "failed";
          f.attempt.reason = why;
          f.measurements.reset();
          f.final_state = nullptr;
        }
      f.final_checkpoint = sim.checkpoint();
      if (!store(cx, [&](db::Database& d) { return db::finish_job(d, claim, cx.owner, f); })) {
        // Our lease ran out (this process was stopped) and another took the
        // job over: its holder writes the results, not us.
        cx.board.message("lost   " + claim.job_id + ": another process holds it now; wrote nothing");
        released = true;
      }
    }
  } catch (const StorageFault&) {
    released = true;  // not the job's fault: it stays resumable (see above)
  } catch (const std::exception& e) {
    f = db::Finished{};
    f.attempt.status = "failed";
    f.attempt.reason = e.what();
    f.attempt.wall_s = elapsed();
    f.attempt.steps = claim.start_step;
    try {
      if (!store(cx, [&](db::Database& d) { return db::finish_job(d, claim, cx.owner, f); })) released = true;
    } catch (const StorageFault&) {
      released = true;
    }
  }
  {
    std::lock_guard<std::mutex> l(cx.board.mutex());
    cx.board.slot(slot_index).active = false;
  }
  if (!released) {
    const bool ok = f.attempt.status == "converged";
    const bool stalled = f.attempt.status == "stalled";
    cx.board.job_ended(ok ? "done" : stalled ? "stalled" : "failed", f.attempt.wall_s);
    const std::string took = std::to_string(f.attempt.steps) + " steps, " + duration(f.attempt.wall_s);
    cx.board.message(std::string(ok ? "done   " : stalled ? "STALLED " : "FAILED ") + claim.job_id + "  " + label +
                     "  " + (ok ? took : stalled ? took + ": " + f.attempt.reason
                                                 : f.attempt.status + ": " + f.attempt.reason));
  }
}

void worker(Context& cx, std::size_t slot_index) {
  while (stop_signal() == 0 && !cx.storage.failed) {
    std::optional<db::Claim> claim;
    try {
      claim = store(cx, [&](db::Database& d) {
        return db::claim_next(d, cx.study_id, cx.owner, cx.lease_s, cx.build,
                              cx.opt.take_over_running);
      });
    } catch (const StorageFault&) {
      return;
    }
    if (!claim) return;
    run_one(cx, slot_index, *claim);
  }
}

std::string shard_label(const RunOptions& opt) {
  if (!opt.shard) return "";
  return " shard " + std::to_string(opt.shard->index) + "/" + std::to_string(opt.shard->count);
}

int dry_run(const Study& study, const RunOptions& opt) {
  std::unordered_map<std::string, std::string> state;
  if (std::filesystem::exists(opt.db_path)) {
    db::Database d(opt.db_path, db::OpenMode::read_only);
    std::vector<std::string> ids;
    for (const auto& j : study.jobs) ids.push_back(j.id);
    for (auto& [id, s] : db::states_of(d, ids)) state[id] = s;
  }
  std::size_t would = 0;
  std::fprintf(opt.out, "study %s%s: %zu jobs (database %s)\n", study.name.c_str(), shard_label(opt).c_str(),
               study.jobs.size(), opt.db_path.c_str());
  for (const auto& j : study.jobs) {
    const auto it = state.find(j.id);
    const std::string s = it == state.end() ? "new" : it->second;
    const bool runs = s == "new" || s == "pending" || s == "interrupted" || (s == "failed" && opt.retry_failed) ||
                      (s == "stalled" && opt.retry_stalled);
    would += runs;
    std::fprintf(opt.out, "  %s  %-11s %-9s %s\n", j.id.c_str(), s.c_str(), runs ? "would run" : "skip",
                 describe(j.varying).c_str());
  }
  std::fprintf(opt.out, "%zu of %zu jobs would run\n", would, study.jobs.size());
  return 0;
}

}  // namespace

int run_study(const Study& whole_study, const RunOptions& opt) {
  // (A shard is a copy; the whole study is used as it is.)
  std::optional<Study> shard_study;
  if (opt.shard) shard_study = study::select_shard(whole_study, *opt.shard);
  const Study& study = shard_study ? *shard_study : whole_study;
  if (opt.dry_run) return dry_run(study, opt);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, opt.jobs > 0 ? opt.jobs : hw);

  auto writer_ptr = std::make_unique<Writer>(opt.db_path, opt.journal);
  Writer& writer = *writer_ptr;
  std::vector<db::JobRecord> records;
  records.reserve(study.jobs.size());
  for (const auto& j : study.jobs) records.push_back({j.id, j.params});
  // A file-size limit (ulimit -f) is a storage fault like a full disk: the
  // write fails (EFBIG) instead of the process dying of SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  std::int64_t study_id = 0;
  std::size_t retried = 0;
  try {
    study_id = writer
                   .call([&](db::Database& d) {
                     const std::int64_t id = db::register_study(d, {study.name, study.title, study.spec}, records,
                                                                 !opt.shard.has_value());
                     if (opt.retry_failed || opt.retry_stalled)
                       retried = db::retry_ended_jobs(d, id, opt.retry_failed, opt.retry_stalled);
                     return id;
                   })
                   .get();
  } catch (const db::DbError& e) {
    std::fprintf(stderr, "granstudy: error: %s (nothing was run)\n", e.what());
    return 1;
  }

  Board board(static_cast<std::size_t>(jobs), opt.progress, opt.quiet);
  StorageHealth storage;
  Context cx{study, opt, writer, board, study_id, db::make_owner_id(),
             std::max(30.0, 2.0 * opt.checkpoint_every + 30.0), db::this_build(), {}, storage};
  for (const auto& j : study.jobs) cx.by_id[j.id] = &j;

  std::vector<std::string> ids;
  for (const auto& j : study.jobs) ids.push_back(j.id);
  struct Counts {
    std::size_t done = 0, stalled = 0, failed = 0, elsewhere = 0;  // elsewhere: running in another process
  };
  auto count_states = [&] {
    Counts c;
    const auto states = store(cx, [&](db::Database& d) { return db::states_of(d, ids); });
    for (const auto& [id, s] : states) {
      c.done += s == "done";
      c.stalled += s == "stalled";
      c.failed += s == "failed";
      c.elsewhere += s == "running";
    }
    return c;
  };
  try {
    const Counts c = count_states();
    board.set_totals(study.jobs.size(), c.done, c.stalled, c.failed);
    if (!opt.quiet && retried > 0)
      std::fprintf(opt.progress, "study %s%s: %zu %s job%s made pending, to run again from step 0\n", study.name.c_str(),
                   shard_label(opt).c_str(), retried,
                   opt.retry_failed && opt.retry_stalled ? "failed or stalled" : opt.retry_failed ? "failed" : "stalled",
                   retried == 1 ? "" : "s");
    if (!opt.quiet)
      std::fprintf(opt.progress, "study %s%s: %zu jobs, %zu done, %s%zu failed; running up to %d at once (database %s)\n",
                   study.name.c_str(), shard_label(opt).c_str(), study.jobs.size(), c.done,
                   c.stalled ? (std::to_string(c.stalled) + " stalled, ").c_str() : "", c.failed, jobs,
                   opt.db_path.c_str());
  } catch (const StorageFault& e) {
    std::fprintf(stderr, "granstudy: error: %s (nothing was run)\n", e.what());
    return 1;
  }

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
  // The main thread shows progress and keeps the leases of running jobs alive.
  auto last_renew = clock_type::now();
  while (!finished) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    board.tick(static_cast<std::size_t>(jobs));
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
  board.finish();
  restore_default_handlers();

  const int sig = stop_signal();
  if (cx.storage.failed) {
    // Nothing more is written: the jobs this process held stay running for
    // an owner that is gone once it exits, so the next run (with space freed,
    // or the file moved) resumes them from their last checkpoints.
    writer_ptr.reset();
    std::signal(SIGXFSZ, SIG_DFL);
    if (cx.storage.busy)
      std::fprintf(opt.out, "study %s%s: stopped: the database was busy (another process held a lock on it for 30 s); "
                            "no job was marked failed for it, run again to resume\n",
                   study.name.c_str(), shard_label(opt).c_str());
    else
      std::fprintf(opt.out, "study %s%s: stopped: the database could not be written; no job was marked failed for it, "
                            "run again once the storage is fixed to resume\n",
                   study.name.c_str(), shard_label(opt).c_str());
    std::fprintf(stderr, "granstudy: error: %s\n", cx.storage.error.c_str());
    return 1;
  }
  Counts c;
  try {
    c = count_states();
  } catch (const StorageFault& e) {
    std::fprintf(stderr, "granstudy: error: %s\n", e.what());
    return 1;
  }
  writer_ptr.reset();  // every transaction committed and the file closed before the caller acts (e.g. requeues)
  std::signal(SIGXFSZ, SIG_DFL);
  const std::size_t ended = c.done + c.stalled + c.failed;
  const std::size_t other = study.jobs.size() - ended;
  std::fprintf(opt.out, "study %s%s: %zu jobs: %zu done, ", study.name.c_str(), shard_label(opt).c_str(),
               study.jobs.size(), c.done);
  if (c.stalled > 0) std::fprintf(opt.out, "%zu stalled, ", c.stalled);
  std::fprintf(opt.out, "%zu failed, %zu not finished", c.failed, other);
  if (c.elsewhere > 0) std::fprintf(opt.out, " (%zu running in another process)", c.elsewhere);
  std::fprintf(opt.out, "\n");
  if (sig != 0 && ended < study.jobs.size()) {
    std::fprintf(opt.out, "stopped by signal %d: running jobs were checkpointed; run again to resume\n", sig);
    return 128 + sig;
  }
  if (c.stalled > 0)
    std::fprintf(opt.out, "stalled jobs ended without reaching ke_stop (their KE stopped falling): "
                          "`granstudy status` says why; figures leave them out\n");
  if (c.failed > 0) std::fprintf(opt.out, "failed jobs run again with --retry-failed; `granstudy status` lists them\n");
  return c.done + c.stalled == study.jobs.size() ? 0 : 1;
}

}  // namespace granstudy::runner
