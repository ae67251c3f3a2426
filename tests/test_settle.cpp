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
#include "engine/scene.hpp"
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
