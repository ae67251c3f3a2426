// Running another program (common/process.hpp): the signals its child starts with.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "common/process.hpp"

namespace granstudy {
namespace {

// A caller that ignores SIGTERM (the task about to requeue itself): its child
// takes SIGTERM at the default action, and dies of it (128 + 15), unless
// sigterm_as_caller keeps it ignored, as `scontrol requeue` of its own task
// needs: then the child outlives the SIGTERM and reports.
TEST(Process, AChildTakesSigtermAsTheCallerOnlyWhenAsked) {
  const auto previous = std::signal(SIGTERM, SIG_IGN);
  const std::vector<std::string> argv = {"sh", "-c", "kill -TERM $$; echo alive"};
  const common::ProcessResult plain = common::run_program(argv);
  common::ProgramOptions keep;
  keep.sigterm_as_caller = true;
  const common::ProcessResult kept = common::run_program(argv, keep);
  std::signal(SIGTERM, previous);
  EXPECT_EQ(plain.exit_status, 128 + SIGTERM) << plain.out << plain.err;
  EXPECT_EQ(plain.out, "");
  EXPECT_EQ(kept.exit_status, 0) << kept.err;
  EXPECT_EQ(kept.out, "alive\n");
}

// An argument a shell would split, expand or run is handed over as it is;
// the child starts in the directory named and writes the files named there
// (relative to the caller's directory), with the environment given.
TEST(Process, ArgumentsReachTheChildUnchangedNoShellBetween) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "granstudy-process-test";
  fs::remove_all(dir);
  const std::string evil = "a'b\"c $(touch PWNED) `touch PWNED`;touch PWNED\nd";
  fs::create_directories(dir / evil);
  common::ProgramOptions o;
  o.working_directory = (dir / evil).string();
  o.stdout_path = (dir / "out.txt").string();
  o.extra_environment = {{"GRANSTUDY_TEST_VALUE", evil}};
  const common::ProcessResult r =
      common::run_program({"sh", "-c", "printf '%s|%s|%s' \"$1\" \"$GRANSTUDY_TEST_VALUE\" \"$(pwd)\"", "sh", evil}, o);
  ASSERT_EQ(r.exit_status, 0) << r.err;
  std::ifstream in(dir / "out.txt");
  const std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got, evil + "|" + evil + "|" + (dir / evil).string());
  EXPECT_FALSE(fs::exists(dir / evil / "PWNED"));
  EXPECT_FALSE(fs::exists("PWNED"));
  fs::remove_all(dir);
}

TEST(Process, AProgramThatIsMissingOrFailsSaysSo) {
  const common::ProcessResult missing = common::run_program({"granstudy-no-such-program"});
  EXPECT_EQ(missing.exit_status, -1);
  EXPECT_NE(missing.err.find("not found on PATH"), std::string::npos) << missing.err;
  common::ProgramOptions nowhere;
  nowhere.working_directory = "/nonexistent/dir";
  const common::ProcessResult no_dir = common::run_program({"true"}, nowhere);
  EXPECT_EQ(no_dir.exit_status, -1);
  EXPECT_NE(no_dir.err.find("/nonexistent/dir"), std::string::npos) << no_dir.err;
  EXPECT_EQ(common::run_program({"sh", "-c", "exit 3"}).exit_status, 3);
}

}  // namespace
}  // namespace granstudy
