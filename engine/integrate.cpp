#include "engine/integrate.hpp"

#include <algorithm>
#include <cmath>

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

// turn_grains' body. Per grain, the operations of the separate passes in
// their order: gravity (force.cpp), v += a F twice (final_integrate, then
// initial_integrate: a F formed once, as each pass forms it), x += dt v,
// the same for w with T, the displacement (max_moved2_loop, neighbor.cpp),
// and the sums zeroed.
template <bool Rotation, bool Uniform>
[[gnu::always_inline]] inline TurnMaxima turn_body(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t,
                                               const Vec3* __restrict x0) {
  const double dt = t.dt, dtf = 0.5 * dt;
  Vec3* __restrict f = s.f.data();
  const double* __restrict mass = s.mass.data();
  // (The grains' mass, or the monodisperse constant: the same number, one stream fewer.)
  const auto m = [&](std::size_t i) { return Uniform ? t.uniform.mass : mass[i]; };
  if (t.gravity != 0.0 && t.gravity_sin == 0.0) {
    for (std::size_t i = a; i < b; ++i) f[i].z -= m(i) * t.gravity;
  } else if (t.gravity != 0.0) {
    const double gx = t.gravity * t.gravity_sin, gz = t.gravity * t.gravity_cos;
    for (std::size_t i = a; i < b; ++i) {
      f[i].x += m(i) * gx;
      f[i].z -= m(i) * gz;
    }
  }
  // The only state here the pair loop has not just touched: the candidates'
  // positions, asked for one range ahead (when measured).
  if (t.measure_displacement)
    for (std::size_t q = b; q < std::min(b + (b - a), s.n_mobile); q += 2) __builtin_prefetch(&x0[q]);
  double* __restrict x = &s.x.data()->x;
  double* __restrict v = &s.v.data()->x;
  double* __restrict fl = &f->x;
  double* __restrict w = &s.omega.data()->x;
  double* __restrict tq = &s.torque.data()->x;
  // Component c (of x, v, w, F, T as flat arrays) of a grain whose dt/2 / m
  // and dt/2 / I are am and ai: both half kicks, the drift, the sums zeroed.
  const auto turn_component = [&](std::size_t c, double am, double ai) [[gnu::always_inline]] {
    const double af = am * fl[c];
    const double vc = (v[c] + af) + af;
    v[c] = vc;
    x[c] = x[c] + dt * vc;
    fl[c] = 0.0;
    if constexpr (Rotation) {
      const double at = ai * tq[c];
      w[c] = (w[c] + at) + at;
      tq[c] = 0.0;
    }
  };
  // With it the largest |v| component (drift_bound's input), of what was
  // just written; a max is exact in any order.
  double speed = 0.0;
  if constexpr (Uniform) {
    const double am = dtf * t.uniform.inv_mass, ai = dtf * t.uniform.inv_inertia;
#pragma omp simd reduction(max : speed)
    for (std::size_t k = 3 * a; k < 3 * b; ++k) {
      turn_component(k, am, ai);
      const double vk = std::fabs(v[k]);
      speed = vk > speed ? vk : speed;
    }
  } else {
    const double* __restrict inv_m = s.inv_mass.data();
    const double* __restrict inv_i = s.inv_inertia.data();
    for (std::size_t i = a; i < b; ++i)
      for (std::size_t c = 3 * i; c < 3 * i + 3; ++c) {
        turn_component(c, dtf * inv_m[i], dtf * inv_i[i]);
        speed = std::max(speed, std::fabs(v[c]));
      }
  }
  TurnMaxima out;
  out.speed = speed;
  if (!t.measure_displacement) return out;
  const Vec3* __restrict xv = s.x.data();
  double worst = 0.0;
#pragma omp simd reduction(max : worst)
  for (std::size_t i = a; i < b; ++i) {
    const double dx = xv[i].x - x0[i].x, dy = xv[i].y - x0[i].y, dz = xv[i].z - x0[i].z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    worst = d2 > worst ? d2 : worst;
  }
  out.moved2 = worst;
  return out;
}

template <bool Rotation>
[[gnu::always_inline]] inline TurnMaxima turn_either(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t,
                                                 const Vec3* x0) {
  return t.uniform.on ? turn_body<Rotation, true>(s, a, b, t, x0) : turn_body<Rotation, false>(s, a, b, t, x0);
}
TurnMaxima turn_sse2(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t, const Vec3* x0) {
  return t.tangential ? turn_either<true>(s, a, b, t, x0) : turn_either<false>(s, a, b, t, x0);
}
GRANSTUDY_TARGET_AVX2 TurnMaxima turn_avx2(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t,
                                       const Vec3* x0) {
  return t.tangential ? turn_either<true>(s, a, b, t, x0) : turn_either<false>(s, a, b, t, x0);
}
GRANSTUDY_TARGET_AVX512 TurnMaxima turn_avx512(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t,
                                           const Vec3* x0) {
  return t.tangential ? turn_either<true>(s, a, b, t, x0) : turn_either<false>(s, a, b, t, x0);
}

}  // namespace

TurnMaxima turn_grains(GrainState& s, std::size_t a, std::size_t b, const StepTurn& t, const Vec3* x0) {
  if (b <= a) return {};
  switch (t.simd) {
    case SimdPath::avx512: return turn_avx512(s, a, b, t, x0);
    case SimdPath::avx2: return turn_avx2(s, a, b, t, x0);
    case SimdPath::sse2: break;
  }
  return turn_sse2(s, a, b, t, x0);
}

void initial_integrate(GrainState& s, double dt, bool tangential, SimdPath path, const UniformGrains& u) {
  if (tangential) half<true, true>(s, dt, path, u);
  else half<true, false>(s, dt, path, u);
}

void final_integrate(GrainState& s, double dt, bool tangential, SimdPath path, const UniformGrains& u) {
  if (tangential) half<false, true>(s, dt, path, u);
  else half<false, false>(s, dt, path, u);
}

double largest_coordinate(const GrainState& s) {
  const double* x = &s.x.data()->x;
  const std::size_t n3 = 3 * s.n_mobile;
  double largest = 0.0;
#pragma omp simd reduction(max : largest)
  for (std::size_t k = 0; k < n3; ++k) {
    const double a = std::fabs(x[k]);
    largest = a > largest ? a : largest;
  }
  return largest;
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
