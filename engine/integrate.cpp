#include "engine/integrate.hpp"

namespace granstudy {

void initial_integrate(GrainState& s, double dt, bool rotation) {
  const double dtf = 0.5 * dt;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    s.v[i] += (dtf * s.inv_mass[i]) * s.f[i];
    s.x[i] += dt * s.v[i];
  }
  if (rotation)
    for (std::size_t i = 0; i < s.n_mobile; ++i) s.omega[i] += (dtf * s.inv_inertia[i]) * s.torque[i];
}

void final_integrate(GrainState& s, double dt, bool rotation) {
  const double dtf = 0.5 * dt;
  for (std::size_t i = 0; i < s.n_mobile; ++i) s.v[i] += (dtf * s.inv_mass[i]) * s.f[i];
  if (rotation)
    for (std::size_t i = 0; i < s.n_mobile; ++i) s.omega[i] += (dtf * s.inv_inertia[i]) * s.torque[i];
}

double ke_per_grain(const GrainState& s, bool rotation) {
  if (s.n_mobile == 0) return 0.0;
  double ke = 0.0;
  for (std::size_t i = 0; i < s.n_mobile; ++i) {
    ke += 0.5 * s.mass[i] * norm2(s.v[i]);
    if (rotation) ke += 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]);
  }
  return ke / static_cast<double>(s.n_mobile);
}

}  // namespace granstudy
