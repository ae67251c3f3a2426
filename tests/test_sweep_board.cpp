// What `granstudy run` prints about its running jobs (cli/sweep_board.hpp),
// read back from a file as a log would hold it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cli/sweep_board.hpp"

namespace granstudy {
namespace {

// A fresh board (in a log: it draws at its first tick) with one job resumed
// at step 4,620,000, after `checks` KE checks of a KE falling tenfold every
// 100,000 steps from 1e-4 at 1000 steps/s; what it printed.
std::string board_after(int checks) {
  std::FILE* f = std::tmpfile();
  if (f == nullptr) throw std::runtime_error("tmpfile");
  {
    cli::SweepBoard board(1, f);
    runner::SweepStart start;
    start.study = "fig7b_tall";
    start.jobs = 3;
    board.sweep_started(start);
    runner::JobStart job;
    job.job_id = "96f80a83deadbeef";
    job.label = "eps=0.5 mu=0.5 seed=4";
    job.start_step = 4620000;
    job.ke_stop = 1e-10;
    board.job_started(0, job);
    RunProgress p;
    p.ke_stop = 1e-10;
    p.steps_per_second = 1000;
    for (int k = 0; k < checks; ++k) {
      p.step = job.start_step + 100000 * k;
      p.ke_per_grain = 1e-4 * std::pow(10.0, -k);
      board.job_checked(0, p);
    }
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

// A job resumed from a checkpoint has a step but no KE check yet: its line
// says it knows no ETA, not that the job is about to end; nor do its first
// four checks (the trend needs five); five of a falling KE give one.
TEST(SweepBoard, AResumedJobShowsNoEtaUntilItsKeFalls) {
  const std::string resumed = board_after(0);
  EXPECT_NE(resumed.find("(resuming at step 4620000)"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("step 4620000"), std::string::npos) << resumed;
  EXPECT_NE(resumed.find("ETA ~?"), std::string::npos) << resumed;
  EXPECT_EQ(resumed.find("ETA ~0s"), std::string::npos) << resumed;
  const std::string four = board_after(4);
  EXPECT_NE(four.find("step 4920000"), std::string::npos) << four;
  EXPECT_NE(four.find("ETA ~?"), std::string::npos) << four;
  // At the fifth check KE 1e-8: two decades to go, 200,000 steps, 200 s.
  const std::string five = board_after(5);
  EXPECT_NE(five.find("ETA ~3m"), std::string::npos) << five;
}

// The sweep's ETA counts whole jobs: a job resumed at step 600,000 that ends
// at 800,000 after 100 s stands for a 400 s job, so three more to go on one
// worker are 20 minutes, not the 5 its attempt alone would say.
TEST(SweepBoard, TheSweepsEtaScalesAResumedJobToItsWholeLength) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    cli::SweepBoard board(1, f);
    runner::SweepStart start;
    start.study = "fig7b_tall";
    start.jobs = 4;
    start.concurrency = 1;
    board.sweep_started(start);
    runner::JobStart job;
    job.job_id = "84ef67eda506dd85";
    job.label = "eps=0.26 mu=10 seed=3";
    job.start_step = 600000;
    job.ke_stop = 1e-10;
    board.job_started(0, job);
    db::Attempt a;
    a.status = RunStatus::converged;
    a.steps = 800000;
    a.wall_s = 100.0;
    board.job_ended(0, db::JobState::done, a);
    board.tick();
  }
  std::fflush(f);
  std::rewind(f);
  std::string text;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
  std::fclose(f);
  EXPECT_NE(text.find("jobs: 1 done, 0 failed, 3 to go of 4  (ETA ~20m)"), std::string::npos) << text;
}

}  // namespace
}  // namespace granstudy
