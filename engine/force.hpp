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

// Monodisperse grains, as in the paper: every mobile grain has one radius and
// one mass, every bed sphere one radius. The pair loop then uses these
// constants instead of per-pair loads and divisions; they are the same
// numbers, so the results are the same bits (tests/test_simd_paths.cpp).
struct UniformGrains {
  bool on = false;
  double radius = 0.0, bed_radius = 0.0, mass = 0.0;
  double meff_pair = 0.0;  // mass * mass / (mass + mass), formed as the pair loop would
};
// Whether `s` is monodisperse, and its constants.
UniformGrains uniform_grains(const GrainState& s);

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
