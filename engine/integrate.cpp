#include "engine/integrate.hpp"

namespace granstudy {

namespace {

// Each loop is element-wise (no reduction), so its SIMD forms perform the
// scalar code's operations on every grain: the same bits on every path.

// v_i += (dt/2 / m_i) F_i  (or w_i += (dt/2 / I_i) T_i).
[[gnu::always_inline]] inline void kick_per_grain(Vec3* __restrict v, const Vec3* __restrict f,
                                                  const double* __restrict inv, double dtf, std::size_t n) {
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double a = dtf * inv[i];
    v[i].x = v[i].x + a * f[i].x;
    v[i].y = v[i].y + a * f[i].y;
    v[i].z = v[i].z + a * f[i].z;
  }
}

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are read as flat double arrays");

// x += dt v, over flat arrays of 3n doubles.
[[gnu::always_inline]] inline void drift(double* __restrict x, const double* __restrict v, double dt, std::size_t n3) {
#pragma omp simd
  for (std::size_t k = 0; k < n3; ++k) x[k] = x[k] + dt * v[k];
}

template <bool First, bool Rotation>
[[gnu::always_inline]] inline void per_grain_half(GrainState& s, double dt) {
  const double dtf = 0.5 * dt;
  const std::size_t n = s.n_mobile;
  kick_per_grain(s.v.data(), s.f.data(), s.inv_mass.data(), dtf, n);
  if constexpr (First) drift(&s.x.data()->x, &s.v.data()->x, dt, 3 * n);
  if constexpr (Rotation) kick_per_grain(s.omega.data(), s.torque.data(), s.inv_inertia.data(), dtf, n);
}

// Monodisperse grains: dt/2 / m and dt/2 / I are the same for every grain, so
// the arrays are flat runs of 3n doubles and the loops need no shuffles.
// (dtf * inv_mass is the product the per-grain loops form, so the bits agree.)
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
  if constexpr (First) drift(&s.x.data()->x, v, dt, n3);
  if constexpr (Rotation) kick(&s.omega.data()->x, &s.torque.data()->x, dtf * u.inv_inertia, n3);
}

// The same bodies for each instruction set (as contact_kernels.cpp).
template <bool First, bool Rotation>
void half_sse2(GrainState& s, double dt, const UniformGrains* u) {
  if (u) uniform_half<First, Rotation>(s, dt, *u);
  else per_grain_half<First, Rotation>(s, dt);
}
template <bool First, bool Rotation>
GRANSTUDY_TARGET_AVX2 void half_avx2(GrainState& s, double dt, const UniformGrains* u) {
  if (u) uniform_half<First, Rotation>(s, dt, *u);
  else per_grain_half<First, Rotation>(s, dt);
}
template <bool First, bool Rotation>
GRANSTUDY_TARGET_AVX512 void half_avx512(GrainState& s, double dt, const UniformGrains* u) {
  if (u) uniform_half<First, Rotation>(s, dt, *u);
  else per_grain_half<First, Rotation>(s, dt);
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

void initial_integrate(GrainState& s, double dt, bool tangential, SimdPath path, const UniformGrains& u) {
  if (tangential) half<true, true>(s, dt, path, u);
  else half<true, false>(s, dt, path, u);
}

void final_integrate(GrainState& s, double dt, bool tangential, SimdPath path, const UniformGrains& u) {
  if (tangential) half<false, true>(s, dt, path, u);
  else half<false, false>(s, dt, path, u);
}

double ke_per_grain(const GrainState& s, bool tangential) {
  if (s.n_mobile == 0) return 0.0;
  // A sum: kept in this scalar order (a SIMD reduction would reorder it).
  double ke = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    ke += 0.5 * s.mass[i] * norm2(s.v[i]);
    if (tangential) ke += 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]);
  }
  return ke / static_cast<double>(s.n_mobile);
}

double rotational_ke_per_grain(const GrainState& s) {
  if (s.n_mobile == 0) return 0.0;
  double ke = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) ke += 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]);
  return ke / static_cast<double>(s.n_mobile);
}

}  // namespace granstudy
