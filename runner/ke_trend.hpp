// An ETA for a settling job. Where its other seeds are done (the same
// parameters, db::Claim::seed_siblings_steps), the steps they took: the
// median's still to go, past the median the largest's. Otherwise, or past
// them all, log KE extrapolated linearly in steps to log ke_stop over the
// recent KE checks (KE falls roughly exponentially once a pile is dense, but
// a stiff pile's KE plateaus and falls in bursts: that ETA jumps from minutes
// to hours where its seeds' steps hold). The board shows it; the owner writes
// it to job_progress. A flow stage's checks are not part of the trend (its
// KE is meant to stay high, docs/model.md "Flow arrest"): the trend starts
// when the flow ends.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"

namespace granstudy::runner {

// The lower of the middle two: a typical seed's, not pulled up by one slow one.
template <class T>
T lower_median(std::vector<T> v) {
  if (v.empty()) return T{};
  std::sort(v.begin(), v.end());
  return v[(v.size() - 1) / 2];
}

class KeTrend {
 public:
  // One KE check; a flow stage's (flow_steps_left > 0) restarts the trend.
  void add(const RunProgress& check) {
    if (check.flow_steps_left > 0) {
      history_.clear();
      return;
    }
    if (check.ke_per_grain > 0)
      history_.emplace_back(static_cast<double>(check.step), std::log(check.ke_per_grain));
    while (history_.size() > 50) history_.pop_front();
  }
  // The steps its done seeds took (any order; empty: none).
  void expect_steps(std::vector<std::int64_t> seed_siblings) {
    std::sort(seed_siblings.begin(), seed_siblings.end());
    siblings_ = std::move(seed_siblings);
  }
  // Seconds to ke_stop from step at steps_per_s; NaN when neither its seeds
  // nor a falling trend say.
  double eta_s(std::int64_t step, double ke, double ke_stop, double steps_per_s) const {
    if (steps_per_s > 0 && !siblings_.empty()) {
      const std::int64_t median = siblings_[(siblings_.size() - 1) / 2];  // (sorted by expect_steps)
      const std::int64_t to = step < median ? median : siblings_.back();
      if (step < to) return static_cast<double>(to - step) / steps_per_s;
    }
    if (history_.size() < 5 || steps_per_s <= 0 || ke <= 0 || ke_stop <= 0) return NAN;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& [x, y] : history_) {
      n += 1; sx += x; sy += y; sxx += x * x; sxy += x * y;
    }
    const double den = n * sxx - sx * sx;
    if (den <= 0) return NAN;
    const double slope = (n * sxy - sx * sy) / den;
    if (slope >= 0) return NAN;
    return (std::log(ke) - std::log(ke_stop)) / -slope / steps_per_s;
  }

 private:
  std::deque<std::pair<double, double>> history_;  // (step, log KE)
  std::vector<std::int64_t> siblings_;              // its done seeds' steps, ascending
};

}  // namespace granstudy::runner
