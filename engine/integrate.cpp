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

// Monodisperse grains: dt/2 / m and dt/2 / I are the same for every grain, so
// the arrays are flat runs of 3n doubles and the loops need no shuffles.
// (dtf * inv_mass is the product the per-grain loops form, so the bits agree.)
static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as flat double arrays");

[[gnu::always_inline]] inline void kick(double* __restrict v, const double* __restrict f, double a, std::size_t n3) {
#pragma omp simd
  for (std::size_t k = 0; k < n3; ++k) v[k] = v[k] + a * f[k];
}

template <bool First, bool Rotation>
[[gnu::always_inline]] inline void uniform_half(GrainState& s, double dt, const UniformGrains& u) {
  const double dtf = 0.5 * dt;
  const std::size_t n3 = 3 * s.n_mobile;
  double* __restrict v = &s.v.data()->x;
  kick(v, &s.f.data()->x, dtf * u.inv_mass, n3);
  if constexpr (First) {
    double* __restrict x = &s.x.data()->x;
#pragma omp simd
    for (std::size_t k = 0; k < n3; ++k) x[k] = x[k] + dt * v[k];
  }
  if constexpr (Rotation) kick(&s.omega.data()->x, &s.torque.data()->x, dtf * u.inv_inertia, n3);
}

// The same bodies for each instruction set (as contact_kernels.cpp).
template <bool First, bool Rotation>
void half_sse2(GrainState& s, double dt, const UniformGrains* u) {
  if (u) uniform_half<First, Rotation>(s, dt, *u);
  else if constexpr (First) first_half<Rotation>(s, dt);
  else second_half<Rotation>(s, dt);
}
template <bool First, bool Rotation>
GRANSTUDY_TARGET_AVX2 void half_avx2(GrainState& s, double dt, const UniformGrains* u) {
  if (u) uniform_half<First, Rotation>(s, dt, *u);
  else if constexpr (First) first_half<Rotation>(s, dt);
  else second_half<Rotation>(s, dt);
}
template <bool First, bool Rotation>
GRANSTUDY_TARGET_AVX512 void half_avx512(GrainState& s, double dt, const UniformGrains* u) {
  if (u) uniform_half<First, Rotation>(s, dt, *u);
  else if constexpr (First) first_half<Rotation>(s, dt);
  else second_half<Rotation>(s, dt);
}

template <bool First, bool Rotation>
void half(GrainState& s, double dt, SimdPath path, const UniformGrains& uniform) {
  const UniformGrains* u = uniform.on ? &uniform : nullptr;
  switch (path) {
    case SimdPath::avx512: half_avx512<First, Rotation>(s, dt, u); return;
    case SimdPath::avx2: half_avx2<First, Rotation>(s, dt, u); return;
    case SimdPath::sse2: half_sse2<First, Rotation>(s, dt, u); return;
  }
}

}  // namespace

void initial_integrate(GrainState& s, double dt, bool rotation, SimdPath path, const UniformGrains& u) {
  if (rotation) half<true, true>(s, dt, path, u);
  else half<true, false>(s, dt, path, u);
}

void final_integrate(GrainState& s, double dt, bool rotation, SimdPath path, const UniformGrains& u) {
  if (rotation) half<false, true>(s, dt, path, u);
  else half<false, false>(s, dt, path, u);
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
