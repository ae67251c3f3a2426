// The sweep's progress on a terminal or in a log (runner::SweepProgress):
// one line per job event ("start", "done", "STALLED", "FAILED", "paused",
// "lost", "restart"), and a block with every running job's step, KE per
// grain, rate and ETA — redrawn in place on a terminal every 0.5 s, printed
// plainly every 30 s otherwise.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "runner/ke_trend.hpp"
#include "runner/sweep_progress.hpp"

namespace granstudy::cli {

class SweepBoard final : public runner::SweepProgress {
 public:
  SweepBoard(std::size_t workers, std::FILE* out);

  void sweep_started(const runner::SweepStart& s) override;
  void job_started(std::size_t worker, const runner::JobStart& j) override;
  void job_checked(std::size_t worker, const RunProgress& p) override;
  void job_restarted(std::size_t worker, const std::string& why) override;
  void job_ended(std::size_t worker, db::JobState state, const db::Attempt& a) override;
  void job_paused(std::size_t worker, std::int64_t step) override;
  void job_lost(std::size_t worker) override;
  void job_abandoned(std::size_t worker) override;
  void tick() override;
  void sweep_ended() override;

 private:
  // What a worker shows about its job.
  struct Slot {
    bool active = false;
    std::string job_id, label;
    std::int64_t step = 0;
    std::int64_t start_step = 0;  // where this attempt began: > 0 resumed from a checkpoint
    double ke = 0, ke_stop = 0, steps_per_s = 0;
    double eta_s = NAN;  // none before the trend has five checks (a resumed job's first lines too)
    std::int64_t flow_steps_left = 0;  // RunProgress::flow_steps_left at the last check
    double cost = 0.0;  // runner::JobStart::estimated_cost
    double expected_wall_s = 0.0;  // runner::JobStart::expected_wall_s (0: timed by its cost)
    runner::KeTrend trend;
  };
  Slot& slot(std::size_t worker);  // (grows: a worker index past the count given is shown too)
  void line_locked(const std::string& text);
  void clear_locked();
  void draw_locked();

  std::vector<Slot> slots_;
  std::FILE* out_;
  bool tty_;
  std::mutex mu_;
  std::chrono::steady_clock::time_point last_{};
  std::size_t drawn_ = 0;
  std::size_t total_ = 0, concurrency_ = 1, finished_here_ = 0;
  db::StateCounts counts_;
  double finished_wall_ = 0.0;  // of the jobs ended here, each a whole job's (a resumed attempt's scaled up)
  double earlier_per_job_ = NAN;  // mean of runner::SweepStart::recent_walls: the ETA until a job ends here
  // The ETA by cost (runner::SweepStart::cost_to_go): wall seconds per unit
  // of estimated cost, of the jobs ended here or, before one has, of the
  // study's recent ones; NaN where a cost is not known (then by job count).
  double cost_to_go_ = 0.0, finished_cost_ = 0.0;
  double earlier_per_cost_ = NAN;
  bool finished_costs_known_ = true;
  // The jobs to go timed by their done seeds' walls (runner::SweepStart::known_*).
  std::size_t known_jobs_ = 0;
  double known_wall_to_go_ = 0.0;
  // Wall seconds a unit of cost takes, or NaN.
  double wall_per_cost() const;
};

// "42s", "7m", "3.1h"; "?" for an unknown (NaN) time.
std::string short_duration(double seconds);

}  // namespace granstudy::cli
