#include "engine/collision.hpp"

#include <algorithm>
#include <cmath>

#include "engine/simulation.hpp"

namespace granstudy {

MeasuredCollision measure_collision(const SimParams& params, const HeadOnCollision& c) {
  SimParams p = params;
  p.gravity = 0.0;
  p.bed = c.against_bed;  // bed spheres are fixed: the scene then has exactly one
  p.ke_stop = 1e-300;
  p.start.clear();
  // (A bed sphere sits on the bed plane z = 0, as in a pile.)
  const Vec3 centre{5.0, 5.0, c.against_bed ? 0.0 : 5.0};
  const Vec3& n = c.normal;
  GrainState s;
  s.Lx = s.Ly = 10.0;
  s.resize(2);
  s.radius = {0.5, 0.5};
  s.mass = {1.0, 1.0};
  s.tag = {0, 1};
  if (c.against_bed) {
    s.n_mobile = 1;
    s.x = {centre + (1.0 + c.gap) * n, centre};
    s.v = {-c.impact_speed * n, Vec3{}};
  } else {
    s.n_mobile = 2;
    const double half = 0.5 + 0.5 * c.gap;
    s.x = {centre - half * n, centre + half * n};
    s.v = {0.5 * c.impact_speed * n, -0.5 * c.impact_speed * n};
  }
  Simulation sim(p, s);
  const GrainState& st = sim.state();
  // Overlap and normal approach speed of grain 0 against grain 1 (or the bed sphere).
  const auto overlap = [&] { return 1.0 - norm(st.x[0] - st.x[1]); };
  const auto approach = [&] { return dot(st.v[0] - (c.against_bed ? Vec3{} : st.v[1]), n); };
  const double v_before = approach();
  double t_start = -1.0, t_end = -1.0;
  double prev = overlap();
  const double dt = sim.dt();
  for (long k = 0; k < 20'000'000 && t_end < 0.0; ++k) {
    sim.step();
    const double now = overlap();
    const double t = static_cast<double>(sim.steps()) * dt;
    if (prev <= 0.0 && now > 0.0) t_start = t - dt * now / (now - prev);
    if (prev > 0.0 && now <= 0.0 && t_start >= 0.0) t_end = t - dt * now / (now - prev);
    prev = now;
  }
  MeasuredCollision m;
  m.complete = t_start >= 0.0 && t_end > t_start;
  m.eps = std::fabs(approach() / v_before);
  m.t_col = t_end - t_start;
  for (std::size_t i = 0; i < st.n_mobile; ++i) m.spin = std::max(m.spin, norm(st.omega[i]));
  return m;
}

}  // namespace granstudy
