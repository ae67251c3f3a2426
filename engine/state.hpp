// The grains, as one array per quantity (structure of arrays).
// Indices 0 .. n_mobile-1 are mobile grains; n_mobile .. size()-1 are the
// fixed bed spheres, which are never integrated. `tag` is a grain's stable
// identity: indices change when grains are spatially sorted, tags never do.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/vec3.hpp"

namespace granstudy {

struct GrainState {
  std::size_t n_mobile = 0;
  double Lx = 0.0, Ly = 0.0;  // periodic box [0, Lx) x [0, Ly); z is open

  std::vector<Vec3> x;       // positions
  std::vector<Vec3> v;       // velocities
  std::vector<Vec3> omega;   // angular velocities
  std::vector<Vec3> f;       // forces
  std::vector<Vec3> torque;  // torques
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<std::int32_t> tag;
  // Derived from mass and radius (refresh_derived), kept so that the
  // integrator multiplies instead of divides.
  std::vector<double> inv_mass, inv_inertia;

  std::size_t size() const { return x.size(); }
  std::size_t n_bed() const { return x.size() - n_mobile; }
  bool is_bed(std::size_t i) const { return i >= n_mobile; }

  void resize(std::size_t n) {
    x.resize(n); v.resize(n); omega.resize(n); f.resize(n); torque.resize(n);
    radius.resize(n); mass.resize(n); tag.resize(n); inv_mass.resize(n); inv_inertia.resize(n);
  }
  void refresh_derived();
};

// Monodisperse grains, as in the paper: every mobile grain and every bed
// sphere has one radius, every mobile grain one mass. The pair loop and the integrator then
// use these constants instead of per-grain loads; they are the same numbers,
// so the results are the same bits (tests/test_simd_paths.cpp).
struct UniformGrains {
  bool on = false;
  double radius = 0.0, mass = 0.0;
  double meff_pair = 0.0;    // mass * mass / (mass + mass), formed as the pair loop would
  double inv_mass = 0.0;     // inv_mass[i] of every mobile grain
  double inv_inertia = 0.0;  // inv_inertia[i] of every mobile grain
};
// The mass of a grain of the model's density 6/pi (m = d^3, docs/model.md
// units), for packings read from files that hold no masses.
inline double unit_density_mass(double radius) { return 8.0 * radius * radius * radius; }

// Whether `s` is monodisperse, and its constants (needs refresh_derived first).
UniformGrains uniform_grains(const GrainState& s);

// Moment of inertia of a solid sphere: I = (2/5) m R^2 (docs/model.md "Units").
inline double sphere_inertia(double m, double r) { return 0.4 * m * r * r; }

inline void GrainState::refresh_derived() {
  inv_mass.resize(size());
  inv_inertia.resize(size());
  for (std::size_t i = 0; i < size(); ++i) {
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / sphere_inertia(mass[i], radius[i]);
  }
}

inline UniformGrains uniform_grains(const GrainState& s) {
  UniformGrains u;
  if (s.n_mobile == 0 || s.inv_mass.size() != s.size()) return u;
  u.radius = s.radius[0];
  u.mass = s.mass[0];
  u.inv_mass = s.inv_mass[0];
  u.inv_inertia = s.inv_inertia[0];
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.radius[i] != u.radius) return UniformGrains{};
    if (!s.is_bed(i) && (s.mass[i] != u.mass || s.inv_mass[i] != u.inv_mass || s.inv_inertia[i] != u.inv_inertia))
      return UniformGrains{};
  }
  u.meff_pair = u.mass * u.mass / (u.mass + u.mass);
  u.on = true;
  return u;
}

}  // namespace granstudy
