// Running another program (runner/process.hpp): the signals its child starts with.
#include <gtest/gtest.h>

#include <csignal>

#include "runner/process.hpp"

namespace granstudy {
namespace {

// A caller that ignores SIGTERM (the task about to requeue itself): its child
// takes SIGTERM at the default action, and dies of it (128 + 15), unless
// sigterm_as_caller keeps it ignored, as `scontrol requeue` of its own task
// needs: then the child outlives the SIGTERM and reports.
TEST(Process, AChildTakesSigtermAsTheCallerOnlyWhenAsked) {
  const auto previous = std::signal(SIGTERM, SIG_IGN);
  const std::vector<std::string> argv = {"sh", "-c", "kill -TERM $$; echo alive"};
  const runner::ProcessResult plain = runner::run_program(argv);
  runner::ProgramOptions keep;
  keep.sigterm_as_caller = true;
  const runner::ProcessResult kept = runner::run_program(argv, keep);
  std::signal(SIGTERM, previous);
  EXPECT_EQ(plain.exit_status, 128 + SIGTERM) << plain.out << plain.err;
  EXPECT_EQ(plain.out, "");
  EXPECT_EQ(kept.exit_status, 0) << kept.err;
  EXPECT_EQ(kept.out, "alive\n");
}

}  // namespace
}  // namespace granstudy
