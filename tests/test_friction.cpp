// Coulomb friction (docs/model.md "Contact law"): |F_t| <= mu |F_n| always, and a
// sliding contact sits exactly on the cone.
#include <gtest/gtest.h>

#include "engine/contact_hertz.hpp"
#include "engine/contact_hooke.hpp"
#include "engine/integrate.hpp"
#include "helpers.hpp"

namespace granstudy {
namespace {

ContactParams paper_contact(double mu) {
  SimParams p;
  p.mu = mu;
  return {p.kn, p.kt(), p.gamma_n_effective(), 0.0, mu, p.dt()};
}

TEST(Coulomb, EvaluatorScalesAStretchedSpringOntoTheCone) {
  const ContactParams cp = paper_contact(0.5);
  ContactInput c{};
  c.del = {0.0, 0.0, 0.999};
  c.rsq = norm2(c.del);
  c.radi = c.radj = 0.5;
  c.meff = 0.5;
  c.dv = {0.3, -0.1, -0.2};
  Vec3 shear{0.01, 0.0, 0.0};  // far beyond the elastic limit
  for (const bool hertz : {false, true}) {
    Vec3 s = shear;
    const ContactForce f = hertz ? HertzContact::evaluate<true>(cp, c, &s, true)
                                 : HookeContact::evaluate<true>(cp, c, &s, true);
    EXPECT_NEAR(f.ft_mag / (cp.mu * f.fn_mag), 1.0, 1e-13);
    // The history was reset onto the cone too: -k_t s alone gives the limit (gamma_t = 0).
    // (Hertz: the history is (delta R_eff)^(1/4)-weighted, contact.hpp.)
    const double scale = hertz ? std::sqrt(std::sqrt(0.001 * 0.25)) : 1.0;
    EXPECT_NEAR(scale * cp.kt * norm(s), cp.mu * f.fn_mag, 1e-10 * f.fn_mag);
    // And s lies in the tangent plane.
    EXPECT_NEAR(dot(s, c.del), 0.0, 1e-15);
  }
}

// An independent step loop over the engine's stages, checking every contact
// of a dense frictional pour at every step.
TEST(Coulomb, NoContactEverLeavesTheConeInADenseRun) {
  SimParams p;
  p.N = 300;
  p.Lx = p.Ly = 5.0;
  p.phi_i = 0.3;
  p.init_ke = 20.0;  // violent start: many sliding contacts
  p.mu = 0.3;
  p.gamma_t = 10.0;  // exercises the damping branch of the yield reset
  Simulation sim(p);
  GrainState s = sim.state();
  NeighborList nl;
  nl.skin = p.skin;
  NeighborScratch scratch;
  ForceSettings fs = sim.force_settings();
  rebuild(s, nl, scratch, true);
  compute_forces(s, nl, fs);
  std::int64_t checked = 0, on_cone = 0;
  for (int stepno = 0; stepno < 30000; ++stepno)
    test::step_observed(s, nl, scratch, fs, [&](const ContactForce& cf) {
      ASSERT_LE(cf.ft_mag, fs.contact.mu * cf.fn_mag * (1 + 1e-12));
      ++checked;
      if (cf.ft_mag > 0.999999 * fs.contact.mu * cf.fn_mag) ++on_cone;
    });
  EXPECT_GT(checked, 100000);
  EXPECT_GT(on_cone, 1000);  // the test did see sliding contacts
}

// A grain sliding over the top of a fixed bed sphere under gravity: while it
// slides, |F_t| = mu |F_n| to round-off, and friction spins it up.
TEST(Coulomb, SlidingContactSitsOnTheCone) {
  SimParams p;
  p.mu = 0.4;
  p.ke_stop = 1e-300;
  GrainState s = test::grains({{Vec3{5, 5, 1.0 - 5e-6}, Vec3{0.5, 0, 0}}, {Vec3{5, 5, 0}, Vec3{}}});
  s.n_mobile = 1;
  s.refresh_derived();
  Simulation sim(p, s);
  NeighborList nl;
  nl.skin = p.skin;
  NeighborScratch scratch;
  const ForceSettings fs = sim.force_settings();
  rebuild(s, nl, scratch, true);
  compute_forces(s, nl, fs);
  int sliding_steps = 0;
  for (int k = 0; k < 600; ++k)
    test::step_observed(s, nl, scratch, fs, [&](const ContactForce& cf) {
      // After the spring saturates (a few steps), the contact slides on the cone.
      if (k >= 100) {
        EXPECT_NEAR(cf.ft_mag / (p.mu * cf.fn_mag), 1.0, 1e-12);
        ++sliding_steps;
      }
    });
  EXPECT_EQ(sliding_steps, 500);
  // Friction at the contact point below the centre opposes the slip (+x) and
  // spins the grain towards rolling: omega_y > 0.
  EXPECT_GT(s.omega[0].y, 1e-3);
  EXPECT_LT(s.v[0].x, 0.5);
}

}  // namespace
}  // namespace granstudy
