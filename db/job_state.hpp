// A job's state, as the `jobs` table stores it (schema.sql's CHECK), and the
// one mapping from how a run ended to the state its job is left in.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "engine/simulation.hpp"

namespace granstudy::db {

enum class JobState {
  pending,      // to run (never claimed, or given back with a checkpoint)
  running,      // claimed by an owner whose lease is live
  interrupted,  // never stored: a running job whose owner is gone or whose lease ran out, as a reader sees it
  done,         // settled below ke_stop into a packing: has results
  stalled,      // its KE stopped falling (docs/model.md "Stopping"): has results, figures leave it out
  did_not_arrest,  // a flow job still flowing at its arrest angle (docs/model.md "Flow arrest"): has results
  failed,       // an error, not a packing, or out of steps: the reason is kept
};
inline constexpr std::size_t kJobStates = 7;

std::string_view to_string(JobState s);
// The stored text ("done", …, and "interrupted"); nullopt for anything else.
std::optional<JobState> parse_job_state(std::string_view text);

// The state a job is left in when a run of it ends with `s`: converged → done,
// stalled → stalled, did_not_arrest → did_not_arrest, interrupted (paused) → pending, not_converged and
// failed → failed.
JobState job_state_after(RunStatus s);

// Done, stalled, did not arrest or failed: nothing more runs unless asked (--retry-*).
constexpr bool has_ended(JobState s) {
  return s == JobState::done || s == JobState::stalled || s == JobState::did_not_arrest || s == JobState::failed;
}

// How many jobs are in each state.
struct StateCounts {
  std::array<std::size_t, kJobStates> n{};
  void add(JobState s, std::size_t k = 1) { n[static_cast<std::size_t>(s)] += k; }
  std::size_t operator[](JobState s) const { return n[static_cast<std::size_t>(s)]; }
  std::size_t ended() const {
    return (*this)[JobState::done] + (*this)[JobState::stalled] + (*this)[JobState::did_not_arrest] +
           (*this)[JobState::failed];
  }
  std::size_t total() const;
};

}  // namespace granstudy::db
