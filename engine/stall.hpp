// The stall rule (docs/model.md "Stopping"): a job whose kinetic energy has
// stopped falling ends as `stalled` instead of running to max_steps.
//
// KE per grain is read at every KE check. During the pour it rises (the
// grains fall), so the watch follows the highest KE seen and starts again
// from each new peak; after the peak, a check whose KE is below 0.9 x the
// lowest KE so far is a new minimum. No new minimum for stall_time (in
// sqrt(d/g)) is a stall. A settling pile's KE falls by orders of magnitude
// in about 100 sqrt(d/g); the longest excursions measured before a pile
// settled anyway lasted 20-35 sqrt(d/g) (docs/model.md), so the default
// of 100 leaves a margin of three.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "engine/force.hpp"
#include "engine/neighbor.hpp"
#include "engine/state.hpp"

namespace granstudy {

struct StallWatch {
  // The fraction of the lowest KE a check must fall below to count as progress.
  static constexpr double kProgress = 0.9;

  double ke_peak = 0.0;                                     // highest KE per grain seen
  double ke_min = std::numeric_limits<double>::infinity();  // lowest since the peak
  std::int64_t min_step = 0;                                // the step of ke_min (or of the peak)

  // The pour is over (docs/model.md "Stopping"): the KE has peaked and, at
  // this check or before, fallen below kPourOver x that peak. Until then
  // ke_stop does not apply: grains that have not yet fallen (at rest at the
  // start, or accelerating at a tiny dt) are not a settled pile.
  static constexpr double kPourOver = 0.5;
  bool pour_over(double ke) const { return ke_peak > 0.0 && std::min(ke_min, ke) < kPourOver * ke_peak; }

  // A flow job (docs/model.md "Flow arrest") whose KE stops falling after the
  // incline is lowered, with half of it held by at least this share of the
  // grains and at least kFlowingGrains of them, is still flowing (a creep, an
  // avalanche): it ends did_not_arrest. A spinner or a rattler holds it in a
  // handful (1-2 of 5000 in every stalled pile measured).
  static constexpr double kFlowingShare = 0.01;
  static constexpr std::size_t kFlowingGrains = 10;

  // Takes one KE check; true when the job has stalled: no new minimum within
  // `window_steps` steps (window_steps <= 0: never).
  bool observe(double ke, std::int64_t step, std::int64_t window_steps) {
    if (ke > ke_peak) {
      ke_peak = ke;
      ke_min = ke;
      min_step = step;
    } else if (ke < kProgress * ke_min) {
      ke_min = ke;
      min_step = step;
    }
    return window_steps > 0 && step - min_step >= window_steps;
  }
};

// Why a job stalled, in one line: the step, its KE per grain against the
// lowest, and the grains that hold most of the kinetic energy (tag, position,
// share), so that a rattler or a leak can be found in the final state. A
// listed grain whose KE is mostly rotation also gets its rotational share, its
// contacts and the angle between its spin axis and the nearest contact
// normal: a grain spinning about the line through its contacts slides on
// none of them, and nothing in the model brakes that spin (docs/model.md
// "Stopping", the axial spinner). Rotation counts where fs.tangential is on.
// How concentrated the KE is: the fewest grains whose KE (rotation included
// where fs.tangential) adds to half the total. A rattler or a leak holds it in
// a few grains, a collective motion (creep, an avalanche) spreads it over many.
std::size_t grains_holding_half_the_ke(const GrainState& s, const ForceSettings& fs);
// Half the KE in at least StallWatch::kFlowingShare of the grains, and in at
// least StallWatch::kFlowingGrains.
bool still_flowing(const GrainState& s, const ForceSettings& fs);

std::string describe_stall(const GrainState& s, const NeighborList& nl, const ForceSettings& fs, const StallWatch& w,
                           std::int64_t step, double ke_per_grain, double window_time);

}  // namespace granstudy
