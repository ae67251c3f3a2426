// Force stage: zero the accumulators, run the pair loop once over the
// neighbor list with the contact law's kernel, add gravity.
#pragma once

#include "engine/contact.hpp"
#include "engine/neighbor.hpp"
#include "engine/params.hpp"
#include "engine/profile.hpp"
#include "engine/simd.hpp"
#include "engine/state.hpp"

namespace granstudy {

struct ForceSettings {
  ContactParams contact;
  ContactLaw law = ContactLaw::hooke;
  // Tangential forces on: the general path (history, torque, rotation). Off
  // only on the frictionless fast path (mu = 0 with fast_path).
  bool tangential = true;
  double gravity = 1.0;
  SimdPath simd = SimdPath::sse2;  // which compiled force-law kernel runs (same bits on every path)
  UniformGrains uniform;           // set from the state by Simulation (off: per-grain radii and masses)
};

// Forces and torques on every mobile grain for the current positions and
// velocities; advances the tangential history in the list. With a profile,
// charges its time to the detection, force-law and scatter stages.
void compute_forces(GrainState& s, NeighborList& nl, const ForceSettings& fs, StageProfile* profile = nullptr);

}  // namespace granstudy
