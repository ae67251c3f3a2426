// The self-requeue of a Slurm task at its time limit (SIGUSR1, runner/signals):
// the task's own array element requeued through scontrol, at most --slurm-requeue times.
#include "common/text.hpp"
#include "runner/slurm.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "db/database.hpp"
#include "db/store.hpp"
#include "common/files.hpp"
#include "common/json_input.hpp"
#include "common/process.hpp"
#include "runner/sbatch_options.hpp"
#include "study/shard.hpp"

namespace granstudy::runner {

using common::ProcessResult;
using common::ProgramOptions;
using common::run_program;

int requeue_this_task(int max_requeues, std::FILE* err) {
  const char* job = std::getenv("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv("SLURM_ARRAY_TASK_ID");
  const char* plain = std::getenv("SLURM_JOB_ID");
  std::string target;
  if (job && *job && task && *task) target = std::string(job) + "_" + task;
  else if (plain && *plain) target = plain;
  else {
    std::fprintf(err, "granstudy: SIGUSR1 outside a Slurm job: checkpointed, not requeued\n");
    return 1;
  }
  const char* rc = std::getenv("SLURM_RESTART_COUNT");
  const long restarts = rc && *rc ? std::strtol(rc, nullptr, 10) : 0;
  if (restarts >= max_requeues) {
    std::fprintf(err,
                 "granstudy: time limit reached after %ld requeues of %s (the most --slurm-requeue allows): "
                 "checkpointed, not requeued; `granstudy slurm resubmit DIR` goes on\n",
                 restarts, target.c_str());
    return 1;
  }
  // scontrol ends this task to requeue it: take no SIGTERM for a failure now,
  // and neither may scontrol, which runs in the task and would die of it
  // before it reports the requeue it made (exit 143, a false "failed").
  std::signal(SIGTERM, SIG_IGN);
  ProgramOptions keep_term;
  keep_term.sigterm_as_caller = true;
  const ProcessResult r = run_program({"scontrol", "requeue", target}, keep_term);
  if (r.exit_status != 0) {
    std::fprintf(err, "granstudy: scontrol requeue %s failed (exit %d): %s", target.c_str(), r.exit_status,
                 (r.err.empty() ? r.out : r.err).c_str());
    return 1;
  }
  std::fprintf(err, "granstudy: time limit near: checkpointed and requeued %s (requeue %ld of at most %d)\n",
               target.c_str(), restarts + 1, max_requeues);
  return 0;
}

}  // namespace granstudy::runner
