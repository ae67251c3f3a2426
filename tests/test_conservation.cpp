// Conservation laws: mu = 0, gamma = 0, no gravity, no bed, a dense periodic
// gas. Momentum is conserved to round-off (every pair force is applied with
// opposite signs); velocity Verlet is symplectic, so the energy error stays
// bounded, ~ (omega dt)^2 of the contact energy, with no drift.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/pair_loop.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

double elastic_energy(const Simulation& sim) {
  double pe = 0.0;
  for_each_contact(sim.state(), sim.neighbors(), sim.force_settings(),
                                        [&](std::size_t, std::size_t, std::size_t, const ContactInput& c,
                                            const ContactForce&) {
                                          const double delta = c.radi + c.radj - std::sqrt(c.rsq);
                                          pe += 0.5 * sim.params().kn * delta * delta;
                                        });
  return pe;
}

Vec3 momentum(const GrainState& s) {
  Vec3 p{};
  for (std::size_t i = 0; i < s.n_mobile; ++i) p += s.mass[i] * s.v[i];
  return p;
}

TEST(Conservation, ElasticFrictionlessGasConservesEnergyAndMomentum) {
  SimParams p;
  p.N = 400;
  p.Lx = p.Ly = 6.0;
  p.phi_i = 0.3;
  p.bed = false;
  p.gravity = 0.0;
  p.mu = 0.0;
  p.eps = 1.0;  // gamma_n = 0
  p.init_ke = 10.0;
  p.ke_stop = 1e-300;
  Simulation sim(p);
  ASSERT_EQ(p.gamma_n_effective(), 0.0);
  const double n = static_cast<double>(sim.state().n_mobile);
  const double e0 = n * sim.ke_per_grain() + elastic_energy(sim);
  const Vec3 p0 = momentum(sim.state());
  double max_dev = 0.0, pe_max = 0.0;
  double first_half = 0.0, second_half = 0.0;
  const int steps = 40000, samples = 400;
  for (int k = 1; k <= samples; ++k) {
    for (int q = 0; q < steps / samples; ++q) sim.step();
    const double pe = elastic_energy(sim);
    const double dev = (n * sim.ke_per_grain() + pe - e0) / e0;
    max_dev = std::max(max_dev, std::fabs(dev));
    pe_max = std::max(pe_max, pe);
    (k <= samples / 2 ? first_half : second_half) += dev / (samples / 2);
  }
  // Bound: 1e-3 of the total energy. The contact energy is at most a few
  // percent of E, and the Verlet error is ~ (pi/45)^2/8 ~ 6e-4 of it.
  EXPECT_LT(max_dev, 1e-3);
  // No drift: the mean error of the second half is not larger than the bound either,
  // and not systematically growing past the fluctuation size.
  EXPECT_LT(std::fabs(second_half - first_half), 5e-4);
  EXPECT_GT(pe_max, 0.0);  // contacts happened
  const Vec3 p1 = momentum(sim.state());
  const double scale = n * std::sqrt(2.0 * 10.0);
  EXPECT_LT(norm(p1 - p0), 1e-12 * scale);
  EXPECT_GT(sim.neighbors().builds, 10);  // across many list rebuilds
}

}  // namespace
}  // namespace granstudy
