// What `granstudy run` prints about its running jobs (cli/sweep_board.hpp),
// read back from a file as a log would hold it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli/sweep_board.hpp"

namespace granstudy {
namespace {

// A study of `jobs` jobs run one at a time, and one of them resumed at step 600,000.
runner::SweepStart sweep_of(std::size_t jobs) {
  runner::SweepStart start;
  start.study = "fig7b_tall";
  start.jobs = jobs;
  start.concurrency = 1;
  return start;
}
runner::JobStart resumed_job() {
  runner::JobStart job;
  job.job_id = "96f80a83deadbeef";
  job.label = "eps=0.5 mu=0.5 seed=4";
  job.start_step = 600000;
  job.ke_stop = 1e-10;
  return job;
}

// What a fresh one-worker board (in a log: it draws at its first tick)
// printed for the events `happen` gave it, then one tick.
std::string printed(const std::function<void(cli::SweepBoard&)>& happen) {
  std::FILE* f = std::tmpfile();
  if (f == nullptr) throw std::runtime_error("tmpfile");
  {
    cli::SweepBoard board(1, f);
    happen(board);
    board.tick();
  }
  std::fflush(f);
  std::rewind(f);
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  return text;
}

// The resumed job after `checks` KE checks of a KE falling tenfold every
// 100,000 steps from 1e-4 at 1000 steps/s.
std::string resumed_after(int checks) {
  return printed([&](cli::SweepBoard& board) {
    board.sweep_started(sweep_of(3));
    const runner::JobStart job = resumed_job();
    board.job_started(0, job);
    RunProgress p;
    p.ke_stop = job.ke_stop;
    p.steps_per_second = 1000;
    for (int k = 0; k < checks; ++k) {
      p.step = job.start_step + 100000 * k;
      p.ke_per_grain = 1e-4 * std::pow(10.0, -k);
      board.job_checked(0, p);
    }
  });
}

// A job resumed from a checkpoint has a step but no KE check yet: its line
// says it knows no ETA, not that the job is about to end; nor do its first
// four checks (the trend needs five); five of a falling KE give one.
TEST(SweepBoard, AResumedJobShowsNoEtaUntilItsKeFalls) {
  const std::string resumed = resumed_after(0);
  EXPECT_NE(resumed.find("(resuming at step 600000)"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("step 600000"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("ETA ~?"), std::string::npos) << resumed;
  EXPECT_EQ(resumed.find("ETA ~0s"), std::string::npos) << resumed;
  const std::string four = resumed_after(4);
  EXPECT_NE(four.find("step 900000"), std::string::npos) << four;
  EXPECT_NE(four.find("ETA ~?"), std::string::npos) << four;
  // At the fifth check KE 1e-8: two decades to go, 200,000 steps, 200 s.
  const std::string five = resumed_after(5);
  EXPECT_NE(five.find("ETA ~3m"), std::string::npos) << five;
}

// Where the job's other seeds are done (runner/ke_trend.hpp), its ETA is their
// steps still to go at its rate, from its first check on: the median's, past it
// the largest's, past them all the KE trend's (here none yet: "?").
std::string with_seeds_done_at(std::int64_t step) {
  return printed([&](cli::SweepBoard& board) {
    board.sweep_started(sweep_of(4));
    runner::JobStart job = resumed_job();
    job.seed_siblings_steps = {2000000, 1000000, 1400000};
    board.job_started(0, job);
    RunProgress p;
    p.ke_stop = job.ke_stop;
    p.steps_per_second = 1000;
    p.step = step;
    p.ke_per_grain = 1e-5;
    board.job_checked(0, p);
  });
}

TEST(SweepBoard, AJobsEtaIsItsDoneSeedsStepsToGo) {
  const std::string early = with_seeds_done_at(600000);  // 800,000 steps to the median: 800 s
  EXPECT_NE(early.find("ETA ~13m"), std::string::npos) << early;
  const std::string past_median = with_seeds_done_at(1500000);  // 500,000 to the largest
  EXPECT_NE(past_median.find("ETA ~8m"), std::string::npos) << past_median;
  const std::string past_all = with_seeds_done_at(2100000);
  EXPECT_NE(past_all.find("ETA ~?"), std::string::npos) << past_all;
}

// `job` started on worker 0 and done at step 800,000 after `wall_s`.
void run_to_step_800000(cli::SweepBoard& board, const runner::JobStart& job, double wall_s) {
  board.job_started(0, job);
  db::Attempt a;
  a.status = RunStatus::converged;
  a.steps = 800000;
  a.wall_s = wall_s;
  board.job_ended(0, db::JobState::done, a);
}

// The sweep's ETA counts whole jobs: the job resumed at step 600,000 that
// ends at 800,000 after 100 s stands for a 400 s job, so three more to go on
// one worker are 20 minutes, not the 5 its attempt alone would say.
TEST(SweepBoard, TheSweepsEtaScalesAResumedJobToItsWholeLength) {
  const std::string text = printed([](cli::SweepBoard& board) {
    board.sweep_started(sweep_of(4));
    run_to_step_800000(board, resumed_job(), 100.0);
  });
  EXPECT_NE(text.find("jobs: 1 done, 0 failed, 3 to go of 4  (ETA ~20m)"), std::string::npos) << text;
}

// The sweep of `jobs` started again on two workers, as many of its jobs
// ended before as `walls` has, in those seconds each.
runner::SweepStart resumed_sweep_of(std::size_t jobs, std::vector<double> walls) {
  runner::SweepStart start = sweep_of(jobs);
  start.concurrency = 2;
  for (std::size_t k = 0; k < walls.size(); ++k) start.states.add(db::JobState::done);
  start.recent_walls = std::move(walls);
  return start;
}

// A sweep started again in a new process has ended no job yet: its ETA comes
// from the study's last ended jobs in the database (runner::SweepStart::
// recent_walls), not "?" until its first job ends; once one ends here, from
// those ended here. Two workers: 600 s and 1200 s a job, four to go, 30 min.
TEST(SweepBoard, AResumedSweepsEtaComesFromTheStudysLastJobsUntilOneEndsHere) {
  const auto sweep = [] { return resumed_sweep_of(6, {600.0, 1200.0}); };
  const std::string before = printed([&](cli::SweepBoard& board) { board.sweep_started(sweep()); });
  EXPECT_NE(before.find("jobs: 2 done, 0 failed, 4 to go of 6  (ETA ~30m)"), std::string::npos) << before;
  const std::string blind = printed([&](cli::SweepBoard& board) { board.sweep_started(sweep_of(6)); });
  EXPECT_NE(blind.find("(ETA ~?)"), std::string::npos) << blind;
  // One job of 3600 s ends here: three to go on two workers, 1.5 h.
  const std::string after = printed([&](cli::SweepBoard& board) {
    board.sweep_started(sweep());
    runner::JobStart job = resumed_job();
    job.start_step = 0;
    run_to_step_800000(board, job, 3600.0);
  });
  EXPECT_NE(after.find("jobs: 3 done, 0 failed, 3 to go of 6  (ETA ~1.5h)"), std::string::npos) << after;
}

// The sweep's ETA weighs what is left by its estimated cost (N sqrt(k_n)):
// a study whose last jobs are its stiffest is not timed by its soft ones
// (fig7b's board said "~8m" for two 6.3e8 jobs of 50 minutes, from the 2e7
// seeds before them). Two ended jobs of cost 1 took 100 s each; two of cost
// 10 to go on two workers: 100 s a unit, 2000 units over 2 workers, 17 min
// (by count: 100 s, "~2m"). Once a job ends here, its own wall per
// cost: one of cost 10 in 3000 s leaves 10 units at 300 s, 50 min.
TEST(SweepBoard, TheSweepsEtaWeighsTheJobsToGoByTheirCost) {
  const auto sweep = [] {
    runner::SweepStart start = resumed_sweep_of(4, {100.0, 100.0});
    start.recent_costs = {1.0, 1.0};
    start.cost_to_go = 20.0;
    return start;
  };
  const std::string before = printed([&](cli::SweepBoard& board) { board.sweep_started(sweep()); });
  EXPECT_NE(before.find("jobs: 2 done, 0 failed, 2 to go of 4  (ETA ~17m)"), std::string::npos) << before;
  runner::SweepStart unknown = sweep();
  unknown.recent_costs = {1.0, 0.0};  // a cost not known: by count
  const std::string by_count = printed([&](cli::SweepBoard& board) { board.sweep_started(unknown); });
  EXPECT_NE(by_count.find("2 to go of 4  (ETA ~2m)"), std::string::npos) << by_count;
  const std::string after = printed([&](cli::SweepBoard& board) {
    board.sweep_started(sweep());
    runner::JobStart job = resumed_job();
    job.start_step = 0;
    job.estimated_cost = 10.0;
    run_to_step_800000(board, job, 3000.0);
  });
  EXPECT_NE(after.find("jobs: 3 done, 0 failed, 1 to go of 4  (ETA ~50m)"), std::string::npos) << after;
}

// Jobs to go whose other seeds are done are timed by those seeds' walls
// (runner::SweepStart::known_*), the others by cost as above: two ended jobs
// of cost 1 took 100 s each; to go, one of cost 10 (1000 s) and two known
// ones of 3000 s and 1800 s, on two workers: 5800 s / 2, 48 min. The known
// 3000 s job ends (in 2500 s): 1800 s + the cost-10 job at this sweep's own
// wall per cost (2500 s for 10 units: 2500 s), over two workers, 36 min.
TEST(SweepBoard, TheSweepsEtaTimesAJobByItsDoneSeeds) {
  const auto sweep = [] {
    runner::SweepStart start = resumed_sweep_of(5, {100.0, 100.0});
    start.recent_costs = {1.0, 1.0};
    start.cost_to_go = 10.0;
    start.known_jobs = 2;
    start.known_wall_to_go = 3000.0 + 1800.0;
    return start;
  };
  const std::string before = printed([&](cli::SweepBoard& board) { board.sweep_started(sweep()); });
  EXPECT_NE(before.find("jobs: 2 done, 0 failed, 3 to go of 5  (ETA ~48m)"), std::string::npos) << before;
  const std::string after = printed([&](cli::SweepBoard& board) {
    board.sweep_started(sweep());
    runner::JobStart job = resumed_job();
    job.start_step = 0;
    job.estimated_cost = 10.0;
    job.expected_wall_s = 3000.0;
    run_to_step_800000(board, job, 2500.0);
  });
  EXPECT_NE(after.find("jobs: 3 done, 0 failed, 2 to go of 5  (ETA ~36m)"), std::string::npos) << after;
}

// A job that joined the study after this run read its file (another run of
// an edited copy added it) is one more job than the file's: the board counts
// it, so that "to go of" does not read as the study's end.
TEST(SweepBoard, AJobThatJoinedTheStudyLaterCountsInTheTotal) {
  const std::string text = printed([](cli::SweepBoard& board) {
    board.sweep_started(sweep_of(2));
    runner::JobStart job = resumed_job();
    job.start_step = 0;
    run_to_step_800000(board, job, 100.0);
    runner::JobStart later = resumed_job();
    later.job_id = "0123456789abcdef";
    later.start_step = 0;
    later.joined_later = true;
    run_to_step_800000(board, later, 100.0);
  });
  EXPECT_NE(text.find("jobs: 2 done, 0 failed, 1 to go of 3"), std::string::npos) << text;
}

}  // namespace
}  // namespace granstudy
