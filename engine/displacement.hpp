// The largest squared displacement of the mobile grains since a reference
// state (neighbor.cpp: when the Verlet list and the contact candidates must be
// chosen again), one SIMD loop compiled for each path, the same on every one.
#pragma once

#include <vector>

#include "engine/simd.hpp"
#include "engine/state.hpp"

namespace granstudy {

// max over mobile grains of |x - x0|²; a NaN position never compares greater
// (a NaN grain is caught by the run's failure check).
double max_moved2(const GrainState& s, const std::vector<Vec3>& x0, SimdPath path);

}  // namespace granstudy
