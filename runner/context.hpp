// What the runner's files share (runner.cpp runs a study, job_run.cpp one job
// on a worker, study_plan.cpp says what a run would do and did): the sweep's
// context, its storage health and the one way a worker writes. Internal to runner/.
#pragma once

#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/store.hpp"
#include "runner/runner.hpp"
#include "runner/sweep_progress.hpp"
#include "runner/writer.hpp"

namespace granstudy::runner {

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
  const study::Study& study;
  const RunOptions& opt;
  Writer& writer;
  SweepProgress& progress;
  std::int64_t study_id;
  std::string owner;
  double lease_s;
  db::BuildInfo build;
  std::map<std::string, const study::Job*> by_id;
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

// One worker: claims jobs of the study one at a time and runs each (job_run.cpp).
void worker(Context& cx, std::size_t worker_index);

// " shard I/N" for a shard, "" for the whole study.
std::string shard_label(const RunOptions& opt);
// `run --dry-run`: each job, its state and whether it would run (study_plan.cpp).
int dry_run(const study::Study& study, const RunOptions& opt);
// The end of a sweep: the counts, what to do about stalled, did-not-arrest and
// failed jobs; the exit status (study_plan.cpp).
int report_storage_fault(const Context& cx);
int report_end(const Context& cx, const db::StateCounts& c, int sig, std::size_t jobs);

}  // namespace granstudy::runner
