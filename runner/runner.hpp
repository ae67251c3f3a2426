// The sweep: a study's jobs run concurrently (oneTBB, one single-threaded
// engine per job), results go to SQLite through one writer, and an
// interrupted sweep resumes where it stopped.
#pragma once

#include <cstdio>
#include <string>

#include "runner/study.hpp"

namespace granstudy::runner {

struct RunOptions {
  std::string db_path;
  int jobs = 0;                    // concurrent simulations; 0 = hardware threads
  bool dry_run = false;
  bool retry_failed = false;
  double checkpoint_every = 60.0;  // seconds between checkpoints of a running job
  bool quiet = false;
  std::FILE* out = stdout;         // listings and the summary
  std::FILE* progress = stderr;    // progress lines
};

// Exit status: 0 every job of the study done (converged), 1 some failed or
// remain, 130 / 143 stopped by SIGINT / SIGTERM (everything committed).
int run_study(const Study& study, const RunOptions& opt);

// The default database path: $GRANSTUDY_DB, else ./granstudy.db.
std::string default_db_path();

// SimParams from a job's stored params_json.
SimParams params_from_json(const nlohmann::json& j);

}  // namespace granstudy::runner
