// Where a step's time goes, stage by stage, when asked for
// (Simulation::set_profile; granstudy-bench prints it). Off by default: then
// no clock is read at all.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <string_view>

namespace granstudy {

enum class Stage : std::size_t {
  neighbor_check,    // has any grain moved more than skin/2?
  neighbor_rebuild,  // wrap, sort, bin, list, history carried over
  candidate_choice,  // the listed pairs near enough to touch before a grain moves contact_skin/2
  contact_detection, // which listed pairs touch: gathered into a batch
  force_law,         // the contact law over the batch (SIMD)
  force_scatter,     // forces and torques back onto the grains, history back into the list, gravity
  integration,       // both velocity-Verlet halves
  ke_check,          // kinetic energy and failure checks every ke_check_every steps
  count
};

constexpr std::size_t kStageCount = static_cast<std::size_t>(Stage::count);

inline std::string_view to_string(Stage s) {
  constexpr std::array<std::string_view, kStageCount> names{
      "neighbor check", "neighbor rebuild", "candidate choice", "contact detection", "force law", "force scatter", "integration",
      "KE check"};
  return names[static_cast<std::size_t>(s)];
}

struct StageProfile {
  std::array<double, kStageCount> seconds{};
  void add(Stage s, double dt) { seconds[static_cast<std::size_t>(s)] += dt; }
  double total() const {
    double t = 0.0;
    for (double x : seconds) t += x;
    return t;
  }
};

// Charges the time since the previous lap to a stage; does nothing without a profile.
class StageClock {
 public:
  explicit StageClock(StageProfile* profile) : profile_(profile) {
    if (profile_) last_ = std::chrono::steady_clock::now();
  }
  void lap(Stage s) {
    if (!profile_) return;
    const auto now = std::chrono::steady_clock::now();
    profile_->add(s, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }

 private:
  StageProfile* profile_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace granstudy
