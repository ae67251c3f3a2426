// Running another program (sbatch, squeue, scontrol; gnuplot for the figures;
// LAMMPS in the benchmark): arguments as a vector, never through a shell, so a
// path or a name that holds a quote, `$(…)`, `;` or a line break is one
// argument and nothing more. The output is captured, or sent to files the
// parent names; the child may start in a directory of its own.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granstudy::common {

// The full path of `name` on $PATH (or `name` itself if it holds a '/' and
// is executable); empty if there is none.
std::optional<std::string> find_program(const std::string& name);

struct ProcessResult {
  int exit_status = -1;  // the program's exit status; 128 + N if killed by signal N; -1 if it did not start
  std::string out, err;  // what it wrote (a stream sent to a file: empty); err: why it did not start
};

struct ProgramOptions {
  // SIGTERM as the caller has it (an ignored one stays ignored in the child),
  // instead of at its default action: for `scontrol requeue` of the task it
  // runs in, whose own SIGTERM from Slurm would otherwise kill it before it
  // reports the requeue it made (runner/slurm.cpp, requeue_this_task).
  bool sigterm_as_caller = false;
  std::string working_directory;  // empty: the caller's
  // A stream written to this file (truncated) instead of captured. Relative
  // paths are the caller's directory's, not the child's.
  std::string stdout_path, stderr_path;
  std::vector<std::pair<std::string, std::string>> extra_environment;  // set over the caller's environment
};

// Runs argv[0] (looked up on $PATH) and waits for it. SIGTERM, SIGINT and
// SIGUSR1 are at their default actions in the child, whatever the caller's
// (SIGTERM not with sigterm_as_caller).
ProcessResult run_program(const std::vector<std::string>& argv, const ProgramOptions& options = {});

}  // namespace granstudy::common
