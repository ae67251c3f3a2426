// Running another program (sbatch, squeue, scontrol): arguments as a vector,
// never through a shell, with its output captured.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace granstudy::runner {

// The full path of `name` on $PATH (or `name` itself if it holds a '/' and
// is executable); empty if there is none.
std::optional<std::string> find_program(const std::string& name);

struct ProcessResult {
  int exit_status = -1;  // the program's exit status; 128 + N if killed by signal N; -1 if it did not start
  std::string out, err;
};

struct ProgramOptions {
  // SIGTERM as the caller has it (an ignored one stays ignored in the child),
  // instead of at its default action: for `scontrol requeue` of the task it
  // runs in, whose own SIGTERM from Slurm would otherwise kill it before it
  // reports the requeue it made (runner/slurm.cpp, requeue_this_task).
  bool sigterm_as_caller = false;
};

// Runs argv[0] (looked up on $PATH) and waits for it. SIGTERM, SIGINT and
// SIGUSR1 are at their default actions in the child, whatever the caller's
// (SIGTERM not with sigterm_as_caller).
ProcessResult run_program(const std::vector<std::string>& argv, const ProgramOptions& options = {});

}  // namespace granstudy::runner
