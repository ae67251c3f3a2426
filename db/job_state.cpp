#include "db/job_state.hpp"

#include <numeric>

namespace granstudy::db {

namespace {
constexpr std::array<std::string_view, kJobStates> kNames = {"pending", "running", "interrupted",   "done",
                                                             "stalled", "did_not_arrest", "failed"};
}

std::string_view to_string(JobState s) { return kNames[static_cast<std::size_t>(s)]; }

std::optional<JobState> parse_job_state(std::string_view text) {
  for (std::size_t i = 0; i < kJobStates; ++i)
    if (kNames[i] == text) return static_cast<JobState>(i);
  return std::nullopt;
}

JobState job_state_after(RunStatus s) {
  switch (s) {
    case RunStatus::converged: return JobState::done;
    case RunStatus::stalled: return JobState::stalled;
    case RunStatus::did_not_arrest: return JobState::did_not_arrest;
    case RunStatus::interrupted: return JobState::pending;
    case RunStatus::not_converged:
    case RunStatus::failed: break;
  }
  return JobState::failed;
}

std::size_t StateCounts::total() const { return std::accumulate(n.begin(), n.end(), std::size_t{0}); }

}  // namespace granstudy::db
