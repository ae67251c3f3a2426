#include "engine/integrate.hpp"

namespace granstudy {

namespace {

// Each loop is element-wise (no reduction), so its SIMD forms perform the
// scalar code's operations on every grain: the same bits on every path.
template <bool Rotation>
[[gnu::always_inline]] inline void first_half(GrainState& s, double dt) {
  const double dtf = 0.5 * dt;
  const std::size_t n = s.n_mobile;
  Vec3* __restrict x = s.x.data();
  Vec3* __restrict v = s.v.data();
  Vec3* __restrict w = s.omega.data();
  const Vec3* __restrict f = s.f.data();
  const Vec3* __restrict tq = s.torque.data();
  const double* __restrict im = s.inv_mass.data();
  const double* __restrict ii = s.inv_inertia.data();
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double a = dtf * im[i];
    const double vx = v[i].x + a * f[i].x, vy = v[i].y + a * f[i].y, vz = v[i].z + a * f[i].z;
    v[i].x = vx;
    v[i].y = vy;
    v[i].z = vz;
    x[i].x = x[i].x + dt * vx;
    x[i].y = x[i].y + dt * vy;
    x[i].z = x[i].z + dt * vz;
  }
  if constexpr (Rotation) {
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const double a = dtf * ii[i];
      w[i].x = w[i].x + a * tq[i].x;
      w[i].y = w[i].y + a * tq[i].y;
      w[i].z = w[i].z + a * tq[i].z;
    }
  }
}

template <bool Rotation>
[[gnu::always_inline]] inline void second_half(GrainState& s, double dt) {
  const double dtf = 0.5 * dt;
  const std::size_t n = s.n_mobile;
  Vec3* __restrict v = s.v.data();
  Vec3* __restrict w = s.omega.data();
  const Vec3* __restrict f = s.f.data();
  const Vec3* __restrict tq = s.torque.data();
  const double* __restrict im = s.inv_mass.data();
  const double* __restrict ii = s.inv_inertia.data();
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double a = dtf * im[i];
    v[i].x = v[i].x + a * f[i].x;
    v[i].y = v[i].y + a * f[i].y;
    v[i].z = v[i].z + a * f[i].z;
  }
  if constexpr (Rotation) {
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) {
      const double a = dtf * ii[i];
      w[i].x = w[i].x + a * tq[i].x;
      w[i].y = w[i].y + a * tq[i].y;
      w[i].z = w[i].z + a * tq[i].z;
    }
  }
}

// The same bodies for each instruction set (as contact_kernels.cpp).
template <bool First, bool Rotation>
void half_sse2(GrainState& s, double dt) {
  if constexpr (First) first_half<Rotation>(s, dt);
  else second_half<Rotation>(s, dt);
}
template <bool First, bool Rotation>
__attribute__((target("avx2"))) void half_avx2(GrainState& s, double dt) {
  if constexpr (First) first_half<Rotation>(s, dt);
  else second_half<Rotation>(s, dt);
}
template <bool First, bool Rotation>
__attribute__((target("avx512f,prefer-vector-width=512"))) void half_avx512(GrainState& s, double dt) {
  if constexpr (First) first_half<Rotation>(s, dt);
  else second_half<Rotation>(s, dt);
}

template <bool First, bool Rotation>
void half(GrainState& s, double dt, SimdPath path) {
  switch (path) {
    case SimdPath::avx512: half_avx512<First, Rotation>(s, dt); return;
    case SimdPath::avx2: half_avx2<First, Rotation>(s, dt); return;
    case SimdPath::sse2: half_sse2<First, Rotation>(s, dt); return;
  }
}

}  // namespace

void initial_integrate(GrainState& s, double dt, bool rotation, SimdPath path) {
  if (rotation) half<true, true>(s, dt, path);
  else half<true, false>(s, dt, path);
}

void final_integrate(GrainState& s, double dt, bool rotation, SimdPath path) {
  if (rotation) half<false, true>(s, dt, path);
  else half<false, false>(s, dt, path);
}

double ke_per_grain(const GrainState& s, bool rotation) {
  if (s.n_mobile == 0) return 0.0;
  // A sum: kept in this scalar order (a SIMD reduction would reorder it).
  double ke = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    ke += 0.5 * s.mass[i] * norm2(s.v[i]);
    if (rotation) ke += 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]);
  }
  return ke / static_cast<double>(s.n_mobile);
}

}  // namespace granstudy
