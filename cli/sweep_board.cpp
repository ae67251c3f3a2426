#include "common/text.hpp"
#include "cli/sweep_board.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace granstudy::cli {

using db::JobState;

std::string short_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  if (s < 90) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 5400) std::snprintf(buf, sizeof buf, "%.0fm", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1fh", s / 3600);
  return buf;
}

SweepBoard::SweepBoard(std::size_t workers, std::FILE* out)
    : slots_(workers), out_(out), tty_(isatty(fileno(out)) != 0) {}

SweepBoard::Slot& SweepBoard::slot(std::size_t worker) {
  if (worker >= slots_.size()) slots_.resize(worker + 1);
  return slots_[worker];
}

void SweepBoard::sweep_started(const runner::SweepStart& s) {
  std::lock_guard<std::mutex> l(mu_);
  total_ = s.jobs;
  counts_ = s.states;
  concurrency_ = static_cast<std::size_t>(std::max(1, s.concurrency));
  if (!s.recent_walls.empty()) {
    double sum = 0.0;
    for (const double w : s.recent_walls) sum += w;
    earlier_per_job_ = sum / static_cast<double>(s.recent_walls.size());
  }
  cost_to_go_ = s.cost_to_go;
  known_jobs_ = s.known_jobs;
  known_wall_to_go_ = s.known_wall_to_go;
  if (!s.recent_walls.empty() && s.recent_costs.size() == s.recent_walls.size()) {
    double walls = 0.0, costs = 0.0;
    bool known = true;
    for (std::size_t k = 0; k < s.recent_walls.size(); ++k) {
      known = known && s.recent_costs[k] > 0.0;
      walls += s.recent_walls[k];
      costs += s.recent_costs[k];
    }
    if (known) earlier_per_cost_ = walls / costs;
  }
  if (const std::string changed = runner::describe_change(s.study, s.change); !changed.empty())
    std::fprintf(out_, "%s\n", changed.c_str());
  if (s.retried > 0)
    std::fprintf(out_, "study %s: %zu %s %s made pending, to run again from step 0\n", s.study.c_str(), s.retried,
                 s.retried_what.c_str(), s.retried == 1 ? "job" : "jobs");
  const std::size_t stalled = s.states[JobState::stalled];
  std::fprintf(out_, "study %s: %s, %zu done, %s%zu failed; running up to %d at once (database %s)\n",
               s.study.c_str(), common::count_of(s.jobs, "job").c_str(), s.states[JobState::done],
               stalled ? (std::to_string(stalled) + " stalled, ").c_str() : "", s.states[JobState::failed],
               s.concurrency, s.db_path.c_str());
  std::fflush(out_);
}

void SweepBoard::job_started(std::size_t worker, const runner::JobStart& j) {
  std::lock_guard<std::mutex> l(mu_);
  Slot& s = slot(worker);
  s = Slot{};
  s.active = true;
  s.job_id = j.job_id;
  s.label = j.label;
  s.step = j.start_step;
  s.start_step = j.start_step;
  s.ke_stop = j.ke_stop;
  s.cost = j.estimated_cost;
  s.expected_wall_s = j.expected_wall_s;
  s.trend.expect_steps(j.seed_siblings_steps);
  if (j.joined_later) {
    ++total_;
    if (j.expected_wall_s > 0) {
      ++known_jobs_;
      known_wall_to_go_ += j.expected_wall_s;
    } else {
      cost_to_go_ += j.estimated_cost;
    }
  }
  line_locked("start  " + j.job_id + "  " + j.label +
              (j.start_step > 0 ? "  (resuming at step " + std::to_string(j.start_step) + ")" : ""));
}

void SweepBoard::job_checked(std::size_t worker, const RunProgress& p) {
  std::lock_guard<std::mutex> l(mu_);
  Slot& s = slot(worker);
  s.step = p.step;
  s.ke = p.ke_per_grain;
  s.ke_stop = p.ke_stop;
  s.steps_per_s = p.steps_per_second;
  s.trend.add(p);
  s.eta_s = s.trend.eta_s(p.step, p.ke_per_grain, p.ke_stop, p.steps_per_second);
  s.flow_steps_left = p.flow_steps_left;
}

void SweepBoard::job_restarted(std::size_t worker, const std::string& why) {
  std::lock_guard<std::mutex> l(mu_);
  slot(worker).start_step = 0;  // (its checkpoint was not taken: from step 0)
  line_locked("restart " + slot(worker).job_id + ": " + why);
}

void SweepBoard::job_ended(std::size_t worker, JobState state, const db::Attempt& a) {
  std::lock_guard<std::mutex> l(mu_);
  Slot& s = slot(worker);
  s.active = false;
  counts_.add(state);
  // The sweep's ETA takes whole jobs: a resumed attempt ran only the steps
  // after its checkpoint, so its wall time is scaled to the job's steps.
  const std::int64_t from = a.start_step.value_or(s.start_step);
  finished_wall_ += from > 0 && a.steps > from ? a.wall_s * static_cast<double>(a.steps) / static_cast<double>(a.steps - from)
                                               : a.wall_s;
  ++finished_here_;
  finished_cost_ += s.cost;
  finished_costs_known_ = finished_costs_known_ && s.cost > 0.0;
  if (s.expected_wall_s > 0 && known_jobs_ > 0) {
    --known_jobs_;
    known_wall_to_go_ = std::max(0.0, known_wall_to_go_ - s.expected_wall_s);
  } else {
    cost_to_go_ = std::max(0.0, cost_to_go_ - s.cost);
  }
  const std::string took = std::to_string(a.steps) + " steps, " + short_duration(a.wall_s);
  if (state == JobState::done) line_locked("done   " + s.job_id + "  " + s.label + "  " + took);
  else if (state == JobState::stalled) line_locked("STALLED " + s.job_id + "  " + s.label + "  " + took + ": " + a.reason);
  else if (state == JobState::did_not_arrest)
    line_locked("DID NOT ARREST " + s.job_id + "  " + s.label + "  " + took + ": " + a.reason);
  else
    line_locked("FAILED " + s.job_id + "  " + s.label + "  " + std::string(to_string(a.status)) + ": " + a.reason);
}

void SweepBoard::job_paused(std::size_t worker, std::int64_t step) {
  std::lock_guard<std::mutex> l(mu_);
  Slot& s = slot(worker);
  s.active = false;
  line_locked("paused " + s.job_id + " at step " + std::to_string(step) + " (checkpointed)");
}

void SweepBoard::job_lost(std::size_t worker) {
  std::lock_guard<std::mutex> l(mu_);
  Slot& s = slot(worker);
  s.active = false;
  line_locked("lost   " + s.job_id + ": another process holds it now; wrote nothing");
}

void SweepBoard::job_abandoned(std::size_t worker) {
  std::lock_guard<std::mutex> l(mu_);
  slot(worker).active = false;
}

void SweepBoard::tick() {
  std::lock_guard<std::mutex> l(mu_);
  const auto now = std::chrono::steady_clock::now();
  const double every = tty_ ? 0.5 : 30.0;
  if (std::chrono::duration<double>(now - last_).count() < every) return;
  last_ = now;
  draw_locked();
}

void SweepBoard::sweep_ended() {
  std::lock_guard<std::mutex> l(mu_);
  drawn_ = 0;
}

void SweepBoard::line_locked(const std::string& text) {
  clear_locked();
  std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
}

void SweepBoard::clear_locked() {
  if (!tty_ || drawn_ == 0) return;
  for (std::size_t i = 0; i < drawn_; ++i) std::fprintf(out_, "\033[1A\033[2K");
  drawn_ = 0;
}

double SweepBoard::wall_per_cost() const {
  if (finished_here_ > 0) return finished_costs_known_ ? finished_wall_ / finished_cost_ : NAN;
  return earlier_per_cost_;
}

void SweepBoard::draw_locked() {
  std::vector<std::string> lines;
  for (const auto& s : slots_) {
    if (!s.active) continue;
    // The label whole (cut to a width, "kn=63246000.0" read as "kn=632").
    // Before a job's first KE check there is no KE or rate to show yet.
    char ke[16] = "   -    ", rate[16] = "     -";
    if (s.steps_per_s > 0) {
      std::snprintf(ke, sizeof ke, "%.2e", s.ke);
      std::snprintf(rate, sizeof rate, "%6.0f", s.steps_per_s);
    }
    // In a flow stage: how long until the arrest starts (the stop's ETA
    // comes from the KE once the flow has ended).
    const std::string eta =
        s.flow_steps_left > 0
            ? "flowing, arrest in ~" +
                  short_duration(s.steps_per_s > 0 ? static_cast<double>(s.flow_steps_left) / s.steps_per_s : NAN)
            : "ETA ~" + short_duration(s.eta_s);
    char buf[512];
    std::snprintf(buf, sizeof buf, "  %s  %-34s step %-9lld KE/grain %s -> %.0e  %s steps/s  %s",
                  s.job_id.substr(0, 8).c_str(), s.label.c_str(), static_cast<long long>(s.step), ke, s.ke_stop, rate,
                  eta.c_str());
    lines.push_back(buf);
  }
  const std::size_t ended = counts_.ended();
  const std::size_t remaining = total_ > ended ? total_ - ended : 0;
  // What is left, in wall seconds: its estimated cost at the wall per cost
  // of the jobs ended here, or before one has, of the study's last ones in
  // the database (a resumed sweep is not blind for an hour), so that the
  // stiff jobs at a study's end are not timed by its soft ones; where a
  // cost is not known, the mean job's wall times the jobs to go. A job whose
  // other seeds are done counts their median wall instead (known_*).
  const double per_cost = wall_per_cost();
  const double per_job = finished_here_ > 0 ? finished_wall_ / static_cast<double>(finished_here_) : earlier_per_job_;
  const std::size_t unknown = remaining > known_jobs_ ? remaining - known_jobs_ : 0;
  const double work =
      known_wall_to_go_ + (unknown == 0                                      ? 0.0
                           : std::isfinite(per_cost) && cost_to_go_ > 0.0 ? per_cost * cost_to_go_
                                                                            : per_job * static_cast<double>(unknown));
  const double eta_all = work / static_cast<double>(std::min(concurrency_, std::max<std::size_t>(remaining, 1)));
  std::string ended_otherwise;  // "2 stalled, 1 did not arrest, "
  if (counts_[JobState::stalled] > 0) ended_otherwise += std::to_string(counts_[JobState::stalled]) + " stalled, ";
  if (counts_[JobState::did_not_arrest] > 0)
    ended_otherwise += std::to_string(counts_[JobState::did_not_arrest]) + " did not arrest, ";
  char head[240];
  std::snprintf(head, sizeof head, "jobs: %zu done, %s%zu failed, %zu to go of %zu  (ETA ~%s)", counts_[JobState::done],
                ended_otherwise.c_str(), counts_[JobState::failed], remaining, total_, short_duration(eta_all).c_str());
  clear_locked();
  std::fprintf(out_, "%s\n", head);
  for (const auto& line : lines) std::fprintf(out_, "%s\n", line.c_str());
  std::fflush(out_);
  drawn_ = tty_ ? lines.size() + 1 : 0;
}

}  // namespace granstudy::cli
