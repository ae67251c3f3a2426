// A batch of touching pairs in structure-of-arrays form: what the pair loop
// (pair_loop.hpp) gathers for the force law, and what the force law gives
// back. The force law then runs over the batch as one SIMD loop
// (evaluate_batch), compiled once per instruction set (contact_kernels.cpp).
//
// Why a batch: in a dense pile about half of the listed pairs touch, and the
// force law is ~100 floating-point operations with a Coulomb branch. Run per
// pair, it is scalar and mispredicts; run over a compact batch, it is
// branch-free SIMD. The batch is small enough to stay in L1 between the
// gather, the force law and the scatter.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/contact.hpp"

namespace granstudy {

struct ContactBatch {
  static constexpr std::size_t capacity = 128;
  std::size_t n = 0;
  // Monodisperse grains and bed (UniformGrains): every radius is this one,
  // and radi/radj, rsq and meff are not filled. The kernel forms |r_ij|^2
  // from dx, dy, dz (the gather's own operations, so the same bits) and
  // m_eff from whether j is a bed sphere (index n_mobile or above). Fewer
  // stores per contact: the gather is bound by them.
  double radius = 0.0;
  double meff_grain = 0.0, meff_bed = 0.0;  // m_eff of a grain-grain and a grain-bed contact
  std::int32_t n_mobile = 0;

  // Which pair: index in the neighbor list, and its two grains.
  alignas(64) std::int32_t pair[capacity];
  alignas(64) std::int32_t i[capacity];
  alignas(64) std::int32_t j[capacity];

  // Input (ContactInput, one array per component).
  alignas(64) double dx[capacity], dy[capacity], dz[capacity], rsq[capacity];
  alignas(64) double radi[capacity], radj[capacity], meff[capacity];
  alignas(64) double dvx[capacity], dvy[capacity], dvz[capacity];
  alignas(64) double rwx[capacity], rwy[capacity], rwz[capacity];  // R_i w_i + R_j w_j
  // Tangential displacement s: in before the force law, updated after it.
  alignas(64) double sx[capacity], sy[capacity], sz[capacity];

  // Output (ContactForce).
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];  // on i
  alignas(64) double tx[capacity], ty[capacity], tz[capacity];  // n x F_t
  alignas(64) double fn_mag[capacity], ft_mag[capacity];         // only with Magnitudes

  ContactInput input(std::size_t t) const {
    return ContactInput{Vec3{dx[t], dy[t], dz[t]}, rsq[t],     radi[t], radj[t], meff[t],
                        Vec3{dvx[t], dvy[t], dvz[t]}, Vec3{rwx[t], rwy[t], rwz[t]}};
  }
  ContactForce force(std::size_t t) const {
    ContactForce cf;
    cf.force = {fx[t], fy[t], fz[t]};
    cf.n_cross_ft = {tx[t], ty[t], tz[t]};
    cf.fn_mag = fn_mag[t];
    cf.ft_mag = ft_mag[t];
    return cf;
  }
  Vec3 shear(std::size_t t) const { return {sx[t], sy[t], sz[t]}; }
};

// The force law over a whole batch. The body is the evaluator of one pair
// (contact_hooke.hpp, contact_hertz.hpp), unchanged; `omp simd` (with
// -fopenmp-simd, no OpenMP runtime) runs it on as many contacts at once as
// the instruction set holds. With -ffp-contract=off every lane performs the
// scalar code's IEEE operations in the scalar code's order, so the SSE2, AVX2
// and AVX-512 instantiations give the same bits (tests/test_simd_paths.cpp).
template <class Evaluator, bool Tangential, bool UpdateHistory, bool Magnitudes, bool Uniform = false>
[[gnu::always_inline]] inline void evaluate_batch(const ContactParams& p, ContactBatch& b) {
  const std::size_t n = b.n;
#pragma omp simd
  for (std::size_t t = 0; t < n; ++t) {
    // (Uniform: one radius for grains and bed alike; m_eff by the partner.)
    const double radi = Uniform ? b.radius : b.radi[t];
    const double radj = Uniform ? b.radius : b.radj[t];
    const double meff = Uniform ? (b.j[t] >= b.n_mobile ? b.meff_bed : b.meff_grain) : b.meff[t];
    const double rsq = Uniform ? norm2(Vec3{b.dx[t], b.dy[t], b.dz[t]}) : b.rsq[t];
    const ContactInput c{Vec3{b.dx[t], b.dy[t], b.dz[t]},    rsq, radi, radj, meff,
                         Vec3{b.dvx[t], b.dvy[t], b.dvz[t]}, Vec3{b.rwx[t], b.rwy[t], b.rwz[t]}};
    Vec3 s{b.sx[t], b.sy[t], b.sz[t]};
    const ContactForce cf = Evaluator::template evaluate<Tangential>(p, c, &s, UpdateHistory);
    b.fx[t] = cf.force.x;
    b.fy[t] = cf.force.y;
    b.fz[t] = cf.force.z;
    if constexpr (Tangential) {
      b.tx[t] = cf.n_cross_ft.x;
      b.ty[t] = cf.n_cross_ft.y;
      b.tz[t] = cf.n_cross_ft.z;
      if constexpr (UpdateHistory) {
        b.sx[t] = s.x;
        b.sy[t] = s.y;
        b.sz[t] = s.z;
      }
    } else {
      b.tx[t] = b.ty[t] = b.tz[t] = 0.0;  // no torque: ContactForce's zeros
    }
    if constexpr (Magnitudes) {
      b.fn_mag[t] = cf.fn_mag;
      b.ft_mag[t] = cf.ft_mag;
    }
  }
}

}  // namespace granstudy
