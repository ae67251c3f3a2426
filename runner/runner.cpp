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

#include "runner/context.hpp"

namespace granstudy::runner {

using study::Job;
using study::Study;

using clock_type = std::chrono::steady_clock;

namespace {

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
    // A job whose other seeds are done is timed by their median wall instead
    // (db::seed_siblings): a stiff point's cost is what its seeds took.
    std::map<std::string, double> seeds_wall;
    const auto states = store(cx, [&](db::Database& d) {
      auto all = db::states_of(d, ids);
      for (const auto& [id, s] : all) {
        if (db::has_ended(s)) continue;
        std::vector<double> walls;
        for (const auto& sib : db::seed_siblings(d, id, params_to_json(cx.by_id.at(id)->params)))
          walls.push_back(sib.wall_s);
        if (const double w = lower_median(walls); w > 0) seeds_wall[id] = w;
      }
      return all;
    });
    for (const auto& [id, s] : states) {
      start.states.add(s);
      if (db::has_ended(s)) continue;
      if (const auto known = seeds_wall.find(id); known != seeds_wall.end()) {
        ++start.known_jobs;
        start.known_wall_to_go += known->second;
      } else {
        start.cost_to_go += study::estimated_cost(cx.by_id.at(id)->params);
      }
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
