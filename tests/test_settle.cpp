// Small settles to a static packing (a few hundred grains, 6d x 6d).
//
// Accepted ranges, and where they come from: frictionless spheres settle to
// random close packing, phi ~ 0.64 with z ~ 6 (docs/model.md figure 2/3 row:
// 0.64 and 6.144 at k_n = 2e5); frictional (mu = 0.5) ones to phi ~ 0.61 and
// z ~ 4.9 in the paper's 50d pile. This pile is only ~12d tall, so the
// pressure and its density are lower, and the bulk is only a few layers; the
// ranges below allow for that while excluding the other regime:
//   mu = 0:   0.615 <= phi <= 0.660,  5.85 <= z <= 6.30
//   mu = 0.5: 0.555 <= phi <= 0.615,  4.30 <= z <= 5.20
#include <gtest/gtest.h>

#include <cmath>

#include "engine/measure.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

Measurements settle(double mu, RunResult& r) {
  SimParams p;
  p.N = 450;
  p.Lx = p.Ly = 6.0;
  p.phi_i = 0.3;
  p.mu = mu;
  p.bulk_bottom = 2.0;
  p.bulk_top = 2.0;
  p.max_steps = 3'000'000;
  Simulation sim(p);
  r = sim.run();
  return measure(sim);
}

TEST(Settle, FrictionlessPileIsRandomClosePacked) {
  RunResult r;
  const Measurements m = settle(0.0, r);
  ASSERT_EQ(r.status, RunStatus::converged) << r.reason;
  EXPECT_LT(r.ke_per_grain, 1e-8);
  EXPECT_GE(m.phi_final, 0.615);
  EXPECT_LE(m.phi_final, 0.660);
  EXPECT_GE(m.coordination_number, 5.85);
  EXPECT_LE(m.coordination_number, 6.30);
  EXPECT_GT(m.n_bulk, 150);
}

TEST(Settle, FrictionalPileIsLooser) {
  RunResult r;
  const Measurements m = settle(0.5, r);
  ASSERT_EQ(r.status, RunStatus::converged) << r.reason;
  EXPECT_GE(m.phi_final, 0.555);
  EXPECT_LE(m.phi_final, 0.615);
  EXPECT_GE(m.coordination_number, 4.30);
  EXPECT_LE(m.coordination_number, 5.20);
  // Distributions are normalised.
  double sum = 0.0;
  for (double v : m.find("P_z")->value) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // Static: no contact is outside the cone, and a few may sit on it.
  EXPECT_LT(m.sliding_fraction, 0.05);
}

TEST(Settle, MaxStepsIsReportedAsNotConverged) {
  SimParams p;
  p.N = 100;
  p.Lx = p.Ly = 5.0;
  p.max_steps = 2000;
  Simulation sim(p);
  const RunResult r = sim.run();
  EXPECT_EQ(r.status, RunStatus::not_converged);
  EXPECT_EQ(r.steps, 2000);
  EXPECT_FALSE(r.reason.empty());
}

// Grains poured from rest have almost no KE before they fall: at k_n = 2e11
// (dt = 1.1e-7) the first checks see KE << ke_stop with nothing yet moved.
// ke_stop applies only after the pour (docs/model.md "Stopping"); before the
// rule this run "converged" at step 1 with z = 0.
TEST(Settle, KeStopWaitsForThePour) {
  SimParams p;
  p.N = 100;
  p.Lx = p.Ly = 4.0;
  p.phi_i = 0.3;
  p.kn = 2e11;
  p.ke_check_every = 1;
  p.max_steps = 300;
  Simulation sim(p);
  EXPECT_LT(sim.ke_per_grain(), p.ke_stop);
  const RunResult r = sim.run();
  EXPECT_EQ(r.status, RunStatus::not_converged) << r.reason;
  EXPECT_EQ(r.steps, 300);
}

// A job's step budget must cover the free fall of the slab's top onto the bed.
TEST(Settle, BudgetShorterThanThePourIsRefused) {
  SimParams p;  // the defaults: a 42 d slab, t_fall = 9.2 sqrt(d/g)
  EXPECT_NO_THROW(validate_budget(p));
  const double needed = std::ceil(pour_time(p) / p.dt());
  EXPECT_NEAR(pour_time(p), std::sqrt(2.0 * (0.5 + 5000 * (M_PI / 6) / (0.13 * 100))), 1e-12);
  p.max_steps = static_cast<std::int64_t>(needed);
  EXPECT_NO_THROW(validate_budget(p));
  p.max_steps -= 1;
  try {
    validate_budget(p);
    ADD_FAILURE() << "a budget one step short of the pour was accepted";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.key, "max_steps");
    EXPECT_NE(e.why.find("the pour cannot finish"), std::string::npos) << e.why;
  }
  SimParams stiff;
  stiff.kn = 1e308;  // dt = 5e-156
  EXPECT_THROW(validate_budget(stiff), ParamError);
  SimParams weightless;  // no gravity: no pour to wait for
  weightless.gravity = 0;
  weightless.max_steps = 1;
  EXPECT_NO_THROW(validate_budget(weightless));
}

// What settled must be a packing (measure.hpp not_a_packing).
TEST(Settle, AnUnfallenSlabIsNotAPacking) {
  Measurements m;
  m.contacts = 0;
  m.n_bulk = 40;
  m.coordination_number = 0.0;
  m.phi_final = 0.3;
  EXPECT_NE(not_a_packing(m).find("no two grains touch"), std::string::npos);
  m.contacts = 3;
  EXPECT_NE(not_a_packing(m).find("z = 0"), std::string::npos);
  m.coordination_number = 6.1;
  m.phi_final = 0.64;
  EXPECT_EQ(not_a_packing(m), "");
  m.phi_final = 0.95;
  EXPECT_NE(not_a_packing(m).find("phi_f"), std::string::npos);
  m.n_bulk = 0;  // an empty bulk: no z to judge, the contacts are enough
  m.coordination_number = m.phi_final = std::nan("");
  EXPECT_EQ(not_a_packing(m), "");
}

TEST(Settle, TooLargeTimeStepFailsWithNaNOrLostGrain) {
  SimParams p;
  p.N = 200;
  p.Lx = p.Ly = 5.0;
  p.phi_i = 0.3;
  p.dt_factor = 0.5;  // ~6 steps per collision with gamma_n: unstable
  p.eps = 0.26;
  p.init_ke = 50;
  p.max_steps = 200000;
  Simulation sim(p);
  const RunResult r = sim.run();
  EXPECT_NE(r.status, RunStatus::converged);
}

}  // namespace
}  // namespace granstudy
