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

// Runs argv[0] (looked up on $PATH) and waits for it. SIGTERM and SIGINT are
// at their default actions in the child, whatever the caller's.
ProcessResult run_program(const std::vector<std::string>& argv);

}  // namespace granstudy::runner
