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

#include <algorithm>
#include <cmath>

#include "engine/measure.hpp"
#include "runner/ke_trend.hpp"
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
  // A poured pile is amorphous: its mean q6 well below hcp's 0.485 (fcc 0.575),
  // and the q6 histogram's mean is that mean to within its bin width.
  EXPECT_GT(m.bond_order_q6, 0.30);
  EXPECT_LT(m.bond_order_q6, 0.46);
  double q6_share = 0.0, q6_mean = 0.0;
  const Distribution& q6 = *m.find("q6");
  for (std::size_t b = 0; b < q6.value.size(); ++b) {
    q6_share += q6.value[b];
    q6_mean += q6.value[b] * 0.5 * (q6.lo[b] + q6.hi[b]);
  }
  EXPECT_NEAR(q6_share, 1.0, 1e-12);
  EXPECT_NEAR(q6_mean, m.bond_order_q6, 0.01);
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

namespace granstudy {
namespace {

// One free grain on an incline: a constant force m g (sin θ, 0, -cos θ), which
// velocity Verlet integrates exactly: v = g t (sin θ, 0, -cos θ). With a flow
// stage the incline is flow_tilt for exactly flow_steps steps, then tilt;
// a restore in the middle gives the same bits.
TEST(Incline, GravityTiltsAndTheFlowStageEndsOnItsStep) {
  SimParams p = test::free_space_params();
  p.gravity = 1.0;
  p.flow_tilt = 30.0;
  p.tilt = 10.0;
  p.stall_time = 0;
  Simulation probe(p, test::grains({{{5, 5, 5}, {}}}));
  const double dt = probe.dt();
  p.flow_time = 400.5 * dt;  // ceil: 401 steps
  ASSERT_EQ(p.flow_steps(), 401);
  Simulation sim(p, test::grains({{{5, 5, 5}, {}}}));
  for (int k = 0; k < 401; ++k) sim.step();
  // The force switches at t1 = 401 dt: up to it the positions are the
  // constant force's exactly; the velocity at a step is Verlet's mean of
  // the two half kicks, so at t1 it holds half a step of the new incline.
  const double pi = std::acos(-1.0), s30 = std::sin(pi / 6), c30 = std::cos(pi / 6);
  const double s10 = std::sin(pi / 18), c10 = std::cos(pi / 18);
  const double t1 = 401 * dt;
  EXPECT_NEAR(sim.state().v[0].x, s30 * (t1 - dt / 2) + s10 * dt / 2, 1e-12);
  EXPECT_NEAR(sim.state().v[0].z, -c30 * (t1 - dt / 2) - c10 * dt / 2, 1e-12);
  EXPECT_NEAR(sim.state().x[0].x, 5 + s30 * t1 * t1 / 2, 1e-12);
  const std::string blob = sim.checkpoint();
  for (int k = 0; k < 600; ++k) sim.step();
  const double t2 = 600 * dt;
  EXPECT_NEAR(sim.state().v[0].x, s30 * (t1 - dt / 2) + s10 * (t2 + dt / 2), 1e-12);
  EXPECT_NEAR(sim.state().v[0].z, -c30 * (t1 - dt / 2) - c10 * (t2 + dt / 2), 1e-12);
  Simulation back = Simulation::restore(p, blob);
  for (int k = 0; k < 600; ++k) back.step();
  EXPECT_EQ(back.state().x, sim.state().x);  // restored after the switch: the same bits
  EXPECT_EQ(back.state().v, sim.state().v);
  // Without an incline the force is -m g z to the bit (the golden dumps rest on it).
  SimParams flat = test::free_space_params();
  flat.gravity = 1.0;
  Simulation a(flat, test::grains({{{5, 5, 5}, {0.1, 0, 0}}}));
  a.step();
  EXPECT_EQ(a.state().f[0].x, 0.0);
  EXPECT_EQ(a.state().f[0].z, -1.0);
}

// A small pile that flows down an incline, then is arrested below the angle
// of repose: the KE stays high while it flows (ke_stop and the stall rule
// wait), then the pile comes to rest as a packing.
TEST(Incline, AFlowingPileIsArrestedIntoAPacking) {
  SimParams p;
  p.N = 300;
  p.Lx = p.Ly = 5.0;
  p.phi_i = 0.3;
  p.mu = 0.5;
  p.bulk_bottom = 1.5;
  p.bulk_top = 1.5;
  p.flow_tilt = 30.0;  // well above a pile's angle of repose (~20 degrees)
  p.flow_time = 40.0;
  p.tilt = 10.0;       // below it: the flow stops
  p.max_steps = 3'000'000;
  Simulation sim(p);
  double ke_in_flow = 0.0;
  bool left_counted = true;  // each check's flow_steps_left, against the flow stage's end
  runner::KeTrend trend;     // the board's and job_progress' ETA, as the runner feeds it
  bool eta_in_flow = false, eta_after = false;
  RunControl c;
  c.on_check = [&](const RunProgress& pr) {
    if (pr.step > p.flow_steps() / 2 && pr.step < p.flow_steps()) ke_in_flow = std::max(ke_in_flow, pr.ke_per_grain);
    left_counted = left_counted && pr.flow_steps_left == std::max<std::int64_t>(0, p.flow_steps() - pr.step);
    trend.add(pr);
    const bool eta = std::isfinite(trend.eta_s(pr.step, pr.ke_per_grain, pr.ke_stop, 1000.0));
    (pr.flow_steps_left > 0 ? eta_in_flow : eta_after) |= eta;
    return true;
  };
  const RunResult r = sim.run(c);
  EXPECT_EQ(r.status, RunStatus::converged) << r.reason;
  EXPECT_GT(r.steps, p.flow_steps());
  EXPECT_GT(ke_in_flow, 1e-2) << "the pile did not flow at 30 degrees";
  EXPECT_TRUE(left_counted);
  // The flow's KE gives no ETA (in it the KE rises and falls as the flow
  // goes); the arrest's falling KE gives one.
  EXPECT_FALSE(eta_in_flow);
  EXPECT_TRUE(eta_after);
  const Measurements m = measure(sim);
  EXPECT_EQ(not_a_packing(m), "");
  EXPECT_GT(m.coordination_number, 3.5);
  EXPECT_LT(m.coordination_number, 5.5);
}

}  // namespace
}  // namespace granstudy
