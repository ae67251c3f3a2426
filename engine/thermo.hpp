// A job's history: what the engine knows at a KE check at no cost (its
// "thermo", as LAMMPS calls it), and which checks a history keeps.
#pragma once

#include <cstdint>

namespace granstudy {

struct Thermo {
  std::int64_t step = 0;
  double time = 0.0;                // step dt, sqrt(d/g)
  double ke_per_grain = 0.0;        // translational + rotational, mgd (docs/model.md "Stopping")
  double rotational_share = 0.0;    // of ke_per_grain; 0 on the frictionless fast path (no rotation)
  double contacts_per_grain = 0.0;  // pairs that touched in the last force stage (bed contacts too) per mobile grain
  std::int64_t neighbor_builds = 0; // Verlet list builds so far
};

// The KE checks a history keeps, by check number k = step / ke_check_every:
// every one of the first 256, then 128 per octave of k (every 2nd in
// [256, 512), every 4th in [512, 1024), ...). At most 256 + 128 log2(k / 256)
// rows for a job of k checks (1400 for 10^5), the early pour in full and the
// late, slow settling evenly on a log time axis; the same checks whether or
// not a job was interrupted and resumed. A job's last check is kept too.
inline bool history_keeps(std::int64_t check) {
  constexpr std::int64_t kPerOctave = 128;
  std::int64_t stride = 1;
  while (check >= 2 * kPerOctave * stride) stride *= 2;
  return check % stride == 0;
}

}  // namespace granstudy
