// Binary collisions against the analytic spring-dashpot solution (docs/model.md
// "Restitution, collision time, timestep").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/collision.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

class HeadOn : public ::testing::TestWithParam<std::tuple<double, double>> {};

// Tolerances: velocity Verlet with a velocity-dependent force evaluates the
// dashpot with the half-step velocity (as LAMMPS does), an error of first
// order in gamma_n dt; the spring alone has a phase error ~ (omega dt)^2/24
// ~ 2e-4 at dt = 0.05 sqrt(m/k_n). Both depend on k_n only through dt_factor,
// so one tolerance holds for k_n = 2e5 and 2e9:
//   |eps/eps_exact - 1| <= 1.25 gamma_n dt + 1e-3,  |t_col/t_exact - 1| <= 0.25 gamma_n dt + 1e-3
// over the worst of 8 start phases (gamma_n dt = 0.056 at eps = 0.26, 0.0057 at 0.88;
// measured worst: 0.64, 1.03 and 0.73 gamma_n dt for eps; 0.21-0.29 gamma_n dt for t_col). And the error is truly first order:
// at dt/4 it must shrink at least threefold, so the run converges to the
// analytic solution rather than merely sitting near it.
// Errors of eps and t_col over collisions whose contact starts at 8 phases
// of the time step: the dashpot force jumps from 0 to m_eff gamma_n v at first
// touch, so a single collision's error depends on where in a step it begins.
struct Errors {
  double eps_max = 0, eps_mean = 0, t_max = 0, t_mean = 0;
};

Errors head_on(double eps, double kn, double dt_factor, double& gamma_dt) {
  SimParams p = test::free_space_params();
  p.kn = kn;
  p.eps = eps;
  p.mu = 0.5;
  p.dt_factor = dt_factor;
  const double gamma = p.gamma_n_effective();
  gamma_dt = gamma * p.dt();
  const double t_exact = collision_time(kn, gamma);
  // An oblique line of centres, so no component is special.
  const Vec3 n = (1.0 / std::sqrt(3.0)) * Vec3{1.0, 1.0, 1.0};
  const double v0 = 1.0;
  Errors e;
  constexpr int phases = 8;
  for (int k = 0; k < phases; ++k) {
    HeadOnCollision setup;
    setup.impact_speed = v0;
    setup.normal = n;
    setup.gap = 0.002 + v0 * p.dt() * k / phases;
    const MeasuredCollision c = measure_collision(p, setup);
    EXPECT_TRUE(c.complete);
    const double de = c.eps / eps - 1, dtc = c.t_col / t_exact - 1;
    e.eps_max = std::max(e.eps_max, std::fabs(de));
    e.t_max = std::max(e.t_max, std::fabs(dtc));
    e.eps_mean += de / phases;
    e.t_mean += dtc / phases;
    EXPECT_LT(c.spin, 1e-12);  // a head-on collision leaves no spin
  }
  return e;
}

TEST_P(HeadOn, GrainGrainRestitutionAndCollisionTime) {
  const auto [eps, kn] = GetParam();
  double gdt, gdt_fine;
  const Errors c = head_on(eps, kn, 0.05, gdt);
  const Errors fine = head_on(eps, kn, 0.0125, gdt_fine);
  std::printf("eps %.2f kn %.0e  gamma_n dt %.4f: eps err max %.2e mean %+.2e | t_col err max %.2e mean %+.2e"
              " | at dt/4: eps mean %+.2e t_col mean %+.2e\n",
              eps, kn, gdt, c.eps_max, c.eps_mean, c.t_max, c.t_mean, fine.eps_mean, fine.t_mean);
  EXPECT_LE(c.eps_max, 1.25 * gdt + 1e-3);
  EXPECT_LE(c.t_max, 0.25 * gdt + 1e-3);
  EXPECT_LE(std::fabs(fine.eps_mean), std::fabs(c.eps_mean) / 3 + 2e-4);
  EXPECT_LE(std::fabs(fine.t_mean), std::fabs(c.t_mean) / 3 + 2e-4);
}

INSTANTIATE_TEST_SUITE_P(PaperValues, HeadOn,
                         ::testing::Combine(::testing::Values(0.26, 0.5, 0.88), ::testing::Values(2e5, 2e9)));

// A grain hitting a fixed bed sphere: m_eff = m, so the equation of motion
// is m delta'' = -k_n delta - m gamma_n delta' and
//   t_col = pi (k_n/m - gamma_n^2/4)^(-1/2),  eps = exp(-gamma_n t_col / 2).
TEST(BedCollision, RestitutionWithEffectiveMassOfTheGrain) {
  for (double eps : {0.26, 0.88}) {
    SimParams p = test::free_space_params();
    p.eps = eps;
    HeadOnCollision setup;
    setup.against_bed = true;
    setup.normal = {0, 0, 1};
    setup.gap = 0.02;
    const MeasuredCollision c = measure_collision(p, setup);
    ASSERT_TRUE(c.complete);
    const double gamma = p.gamma_n_effective();
    const double t_exact = std::numbers::pi / std::sqrt(p.kn - gamma * gamma / 4.0);
    const double eps_exact = std::exp(-gamma * t_exact / 2.0);
    EXPECT_LE(std::fabs(c.eps / eps_exact - 1), 1.25 * gamma * p.dt() + 1e-3);
    EXPECT_LE(std::fabs(c.t_col / t_exact - 1), 0.25 * gamma * p.dt() + 1e-3);
    // And it differs from the grain-grain value, so the test can tell m_eff apart.
    EXPECT_GT(std::fabs(eps_exact - eps), 0.02);
  }
}

TEST(Restitution, GammaFromEpsInvertsEpsFromGamma) {
  for (double kn : {2e5, 2e7, 2e9})
    for (double eps : {0.1, 0.26, 0.5, 0.88, 0.99})
      EXPECT_NEAR(eps_from_gamma_n(kn, gamma_n_from_eps(kn, eps)), eps, 1e-12);
  // docs/model.md: gamma_n = 50 gives eps ~ 0.883 at k_n = 2e5.
  EXPECT_NEAR(eps_from_gamma_n(2e5, 50.0), 0.883, 5e-4);
}

}  // namespace
}  // namespace granstudy

namespace granstudy {
namespace {

// Hertz (engine/restitution.hpp): the damping scales as (delta R_eff)^(1/4),
// so the restitution is the requested one at every impact speed. Measured
// in the engine (velocity Verlet on the real contact geometry) against the
// dimensionless equation integrated by RK4: two independent integrations.
double hertz_eps_measured(double eps, double v0, double dt_factor, double phase) {
  SimParams p = test::free_space_params();
  p.contact = ContactLaw::hertz;
  p.eps = eps;
  p.dt_factor = dt_factor;
  HeadOnCollision setup;
  setup.impact_speed = v0;
  setup.normal = (1.0 / std::sqrt(3.0)) * Vec3{1.0, 1.0, 1.0};
  setup.gap = v0 * p.dt() * (2.0 + phase);
  const MeasuredCollision c = measure_collision(p, setup);
  EXPECT_TRUE(c.complete);
  return c.eps;
}

TEST(HertzCollision, RestitutionIsTheRequestedOneAtEveryImpactSpeed) {
  for (double eps : {0.26, 0.5, 0.88}) {
    for (double v0 : {0.003, 0.03, 0.3, 3.0}) {
      double worst = 0, mean = 0, mean_fine = 0;
      constexpr int phases = 4;
      for (int k = 0; k < phases; ++k) {
        const double e = hertz_eps_measured(eps, v0, 0.05, double(k) / phases) / eps - 1;
        worst = std::max(worst, std::fabs(e));
        mean += e / phases;
        mean_fine += (hertz_eps_measured(eps, v0, 0.0125, double(k) / phases) / eps - 1) / phases;
      }
      std::printf("hertz eps %.2f v0 %-5g: eps err worst %.2e mean %+.2e, at dt/4 mean %+.2e\n", eps, v0, worst, mean,
                  mean_fine);
      // Measured worst: 1.6e-2 (eps 0.26, v0 3), 9e-4 at eps 0.88; first order in
      // dt, and well inside the Hooke law's error at the same dt_factor (HeadOn).
      EXPECT_LE(worst, 0.02) << "eps " << eps << " v0 " << v0;
      EXPECT_LE(std::fabs(mean_fine), std::fabs(mean) / 3 + 3e-4) << "eps " << eps << " v0 " << v0;
    }
  }
}

TEST(HertzCollision, DampingInvertsRestitution) {
  for (double kn : {2e5, 2e9})
    for (double eps : {0.1, 0.26, 0.5, 0.88, 0.99})
      EXPECT_NEAR(hertz_eps_from_gamma_n(kn, hertz_gamma_n_from_eps(kn, eps)), eps, 1e-6 * eps);
  EXPECT_EQ(hertz_eps_from_beta(0.0), 1.0);
  EXPECT_EQ(hertz_eps_from_beta(3.0), 0.0);  // overdamped: the grains stick
  // Small beta: the energy lost is beta times the undamped collision's
  // integral of x^(1/4) x'^2, so 1 - eps is linear in beta near 0.
  const double slope = (1 - hertz_eps_from_beta(1e-3)) / 1e-3;
  EXPECT_NEAR((1 - hertz_eps_from_beta(2e-3)) / 2e-3, slope, 2e-3 * slope);
}

}  // namespace
}  // namespace granstudy
