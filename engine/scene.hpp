// The generated start of a run (docs/model.md "Scene"): rough bed, grains
// poured at phi_i, optional initial velocities. A start read from a file is
// lammps_io.hpp's.
#pragma once

#include <cstdint>

#include "engine/params.hpp"
#include "engine/state.hpp"

namespace granstudy {

// Bed spheres (diameter d = 1) centred in z = 0 by 2D random sequential
// addition, then sweeps over fine grids that add a sphere wherever one still
// fits and wherever a point is farther than 0.9 d from every bed centre, so
// that no grain can be pushed through.
void place_bed(GrainState& s, std::uint64_t seed);

// N grains uniform in the slab above the bed, no overlaps, O(N) with a cell grid.
void place_grains(GrainState& s, const SimParams& p);

// Random velocities with mean kinetic energy per grain exactly init_ke, zero momentum.
void set_initial_velocities(GrainState& s, double init_ke, std::uint64_t seed);

// The generated scene of docs/model.md for these parameters.
GrainState build_scene(const SimParams& p);

}  // namespace granstudy
