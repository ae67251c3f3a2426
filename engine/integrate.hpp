// Integrate stage: velocity Verlet for x, v and omega, split into the two
// halves of a step (as LAMMPS fix nve/sphere). Bed spheres are never moved.
//   initial_integrate: v += dt/2 F/m;  x += dt v;  w += dt/2 T/I
//   (neighbor and force stages run in between)
//   final_integrate:   v += dt/2 F/m;  w += dt/2 T/I
#pragma once

#include "engine/simd.hpp"
#include "engine/state.hpp"

namespace granstudy {

// `tangential`: the grains rotate (tangential forces are on, so torques act;
// SimParams::tangential()). `path`: the instruction set the loops run on;
// `uniform` (when on): the monodisperse constants, for flat loops. Every
// choice gives the same bits.
void initial_integrate(GrainState& s, double dt, bool tangential, SimdPath path = SimdPath::sse2,
                       const UniformGrains& uniform = {});
void final_integrate(GrainState& s, double dt, bool tangential, SimdPath path = SimdPath::sse2,
                     const UniformGrains& uniform = {});

// Kinetic energy per mobile grain, translational + rotational when the grains
// rotate (docs/model.md "Stopping").
double ke_per_grain(const GrainState& s, bool tangential);
// Its rotational part alone.
double rotational_ke_per_grain(const GrainState& s);

}  // namespace granstudy
