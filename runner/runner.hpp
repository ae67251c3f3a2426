// The sweep: a study's jobs run concurrently (oneTBB, one single-threaded
// engine per job), results go to SQLite through one writer, and an
// interrupted sweep resumes where it stopped.
#pragma once

#include <cstdio>
#include <string>

#include <optional>

#include "db/database.hpp"
#include "study/shard.hpp"
#include "study/study.hpp"
#include "runner/sweep_progress.hpp"

namespace granstudy::runner {

struct RunOptions {
  std::string db_path;
  int jobs = 0;                    // concurrent simulations; 0 = hardware threads
  bool dry_run = false;
  bool retry_failed = false;
  bool retry_stalled = false;      // run stalled jobs again from step 0 (after a change of engine or stall rule)
  double checkpoint_every = 60.0;  // seconds between checkpoints of a running job
  // Seconds between progress rows (step, KE, rate, ETA for `status`) of a
  // running job, from its first KE check on; 0: with the checkpoints only.
  double progress_every = 2.0;
  // Run only this shard's jobs (shard.hpp); only they are registered in the database.
  std::optional<study::Shard> shard;
  db::Journal journal = db::Journal::wal;  // rollback for a shard file on a cluster's shared filesystem
  bool take_over_running = false;          // the file has one writer at a time (db::claim_next)
  std::FILE* out = stdout;         // listings and the summary
  SweepProgress* progress = nullptr;  // told what runs (cli/sweep_board.*); nothing shown when null
};

// Exit status: 0 every job of the study (or shard) done (converged), 1 some
// failed or remain, 130 / 143 / 138 stopped by SIGINT / SIGTERM / SIGUSR1
// (everything committed, the database closed).
int run_study(const study::Study& study, const RunOptions& opt);



}  // namespace granstudy::runner
