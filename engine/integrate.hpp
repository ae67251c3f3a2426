// Integrate stage: velocity Verlet for x, v and omega, split into the two
// halves of a step (as LAMMPS fix nve/sphere). Bed spheres are never moved.
//   initial_integrate: v += dt/2 F/m;  x += dt v;  w += dt/2 T/I
//   (neighbor and force stages run in between)
//   final_integrate:   v += dt/2 F/m;  w += dt/2 T/I
// Between checks a step's final half and the next step's initial half run
// inside the force stage, grain by grain (StepTurn, turn_grains).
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

// The turn between two steps, folded into the force stage's sweep
// (docs/performance.md "Folded step"). The pair list is a half list whose
// partners follow their owner (neighbor.hpp), so once the pair loop is past
// owner i nothing in it reads grain i again and F_i, T_i are complete: the
// grain's step can end there (gravity, the second half kick) and the next one
// start (the first half kick, the drift), while its state is still in the
// caches, instead of in passes over every grain after the loop. Each
// grain gets the operations of those passes in their order: the same bits.
struct StepTurn {
  double dt = 0.0;
  bool tangential = true;
  SimdPath simd = SimdPath::sse2;
  UniformGrains uniform;
  // Gravity as the force stage adds it (ForceSettings): -m g z, or on an
  // incline m g (sin θ, 0, -cos θ).
  double gravity = 0.0, gravity_sin = 0.0, gravity_cos = 1.0;
  // The mobile force sums are zero on entry (the previous force stage was
  // folded too and zeroed them): only the bed's need zeroing.
  bool mobile_sums_zero = false;
  // In: whether the turn measures each grain's displacement from the
  // contact candidates' positions (moved2), or only the largest speed from
  // which the caller bounds it (drift_bound, neighbor.hpp), sparing the
  // stream of those positions in a step whose bound leaves room.
  bool measure_displacement = true;
  // Out: the largest squared displacement from the contact candidates'
  // positions after the drift (the next step's moved2_since_candidates),
  // when measured; and, always, the largest |v| component of the drift.
  double moved2 = 0.0;
  double speed_max = 0.0;
};

// What turn_grains found over its grains (StepTurn's out values).
struct TurnMaxima {
  double moved2 = 0.0, speed = 0.0;
};

// Grains [a, b) of a force stage whose pairs are all summed: add gravity,
// the second half kick (the step ends), the first half kick and drift of the
// next step, the displacement from x0 (when t.measure_displacement), and
// zero F and T for the next force stage.
TurnMaxima turn_grains(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t, const Vec3* x0);

// The largest |x| component of a mobile grain (drift_bound's reach).
double largest_coordinate(const GrainState& s);

// Kinetic energy per mobile grain, translational + rotational when the grains
// rotate (docs/model.md "Stopping").
double ke_per_grain(const GrainState& s, bool tangential);
// Its rotational part alone.
double rotational_ke_per_grain(const GrainState& s);

}  // namespace granstudy
