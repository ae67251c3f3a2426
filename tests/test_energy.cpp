// Energy bookkeeping of the frictional contact (issue: jobs that never
// settle). A grain spinning in a cage of six fixed spheres, gamma_t = 0:
// sliding and the normal dashpot may take energy out, nothing may put any in.
// Total energy = kinetic (translation + rotation) + normal spring + tangential
// spring, each contact's springs as docs/model.md defines them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "helpers.hpp"

namespace granstudy {
namespace {

struct Energy {
  double kinetic = 0, normal = 0, tangential = 0;
  double total() const { return kinetic + normal + tangential; }
};

Energy energy(const Simulation& sim) {
  const GrainState& s = sim.state();
  const NeighborList& nl = sim.neighbors();
  const SimParams& p = sim.params();
  Energy e;
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    e.kinetic += 0.5 * s.mass[i] * norm2(s.v[i]) + 0.5 * sphere_inertia(s.mass[i], s.radius[i]) * norm2(s.omega[i]);
  for (std::size_t i = 0; i < s.n_mobile; ++i)
    for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k) {
      const auto j = static_cast<std::size_t>(nl.partner[k]);
      const double rsum = s.radius[i] + s.radius[j];
      const double delta = rsum - norm(s.x[i] - s.x[j]);  // the cage is far from the box edges: no image
      if (delta <= 0) continue;
      const double reff = s.radius[i] * s.radius[j] / rsum;
      // Normal: the integral of k_n delta (Hooke) or k_n sqrt(R_eff delta) delta (Hertz).
      const bool hertz = p.contact == ContactLaw::hertz;
      e.normal += hertz ? 0.4 * p.kn * std::sqrt(reff) * delta * delta * std::sqrt(delta) : 0.5 * p.kn * delta * delta;
      // Tangential: k_t |s|^2 / 2 for both laws (the Hertz history is weighted
      // so that this is its spring energy: engine/contact.hpp).
      e.tangential += 0.5 * p.kt() * norm2(nl.shear[static_cast<std::size_t>(k)]);
    }
  return e;
}

// One mobile grain at the centre, six fixed spheres pressing on it with
// overlap 1e-3, spun about an oblique axis and knocked sideways.
Simulation caged_spinner(ContactLaw law, double dt_factor, double kick, double eps) {
  SimParams p = test::free_space_params();
  p.bed = true;
  p.contact = law;
  p.mu = 0.5;
  p.gamma_t = 0.0;
  p.dt_factor = dt_factor;
  p.stall_time = 0;
  p.eps = eps;
  const Vec3 c{5, 5, 5};
  const double d = 1.0 - 1e-3;
  GrainState s = test::grains({{c, kick * Vec3{0.003, -0.002, 0.001}},
                               {c + Vec3{d, 0, 0}, {}}, {c - Vec3{d, 0, 0}, {}},
                               {c + Vec3{0, d, 0}, {}}, {c - Vec3{0, d, 0}, {}},
                               {c + Vec3{0, 0, d}, {}}, {c - Vec3{0, 0, d}, {}}});
  s.n_mobile = 1;
  s.omega[0] = {0.3, 0.5, 0.8};
  return Simulation(p, s);
}

// Energy sampled every step; its maximum over each window of 40 000 steps
// (about 100 oscillations of a contact) may not exceed the previous window's
// beyond round-off. (Velocity Verlet's energy oscillates by O((omega dt)^2)
// within a window; a window's maximum only falls where energy leaves.)
void expect_energy_never_grows(ContactLaw law) {
  // Nearly elastic normal contacts (eps = 0.999), so that a leak is not
  // hidden by the dashpot; knocked 10x harder than it spins, so that the
  // overlaps breathe while the tangential springs are loaded.
  // At half the default time step: at dt_factor 0.05 velocity Verlet's
  // energy envelope, O((omega dt)^2), can still rise by ~1e-5 from one window
  // to the next (Hertz, 7.5e-6 once in 20 windows since the step-0 forces hold
  // the history, docs/model.md); at 0.025 and 0.0125 every window falls by
  // more than 1e-5. A gain of the contact law itself does not shrink with dt:
  // the unweighted Hertz history gained 0.1-0.3 % per window.
  Simulation sim = caged_spinner(law, 0.025, 10.0, 0.999);
  constexpr int steps = 800'000, window = 40'000;
  double window_max = 0, prev_max = 0, first_max = 0;
  for (int n = 1; n <= steps; ++n) {
    sim.step();
    window_max = std::max(window_max, energy(sim).total());
    if (n % window != 0) continue;
    if (n == window) first_max = window_max;
    else EXPECT_LE(window_max, prev_max * (1 + 1e-12)) << to_string(law) << ": energy grew by step " << n;
    prev_max = window_max;
    window_max = 0;
  }
  std::printf("%s: energy max %.10e in the first window, %.10e in the last\n", std::string(to_string(law)).c_str(),
              first_max, prev_max);
}

TEST(Energy, CagedSpinnerHookeNeverGains) { expect_energy_never_grows(ContactLaw::hooke); }
// Failed before the Hertz history was weighted (contact.hpp): +0.1 to +0.3 %
// per window from step 220 000 on.
TEST(Energy, CagedSpinnerHertzNeverGains) { expect_energy_never_grows(ContactLaw::hertz); }

}  // namespace
}  // namespace granstudy
