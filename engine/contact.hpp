// The contact force law of docs/model.md ("Contact law"): a pure function of one
// pair's geometry and velocities plus its stored tangential displacement.
// The spring-dashpot algebra is written once here; the Hooke and Hertz
// evaluators (contact_hooke.hpp, contact_hertz.hpp) differ only in the factors
// that multiply the stiffness and the damping terms.
#pragma once

#include <cmath>

#include "engine/vec3.hpp"

namespace granstudy {

struct ContactParams {
  double kn = 0, kt = 0;            // stiffnesses
  double gamma_n = 0, gamma_t = 0;  // damping rates
  double mu = 0;                    // Coulomb coefficient
  double dt = 0;                    // time step, for s += v_t dt
};

// One touching pair, as seen from grain i.
struct ContactInput {
  Vec3 del;           // r_ij = x_i - x_j (minimum image)
  double rsq;         // |r_ij|^2, < (Ri + Rj)^2
  double radi, radj;  // Ri, Rj
  double meff;        // m_i m_j / (m_i + m_j), or m_i against a bed sphere
  Vec3 dv;            // v_i - v_j
  Vec3 rw;            // R_i omega_i + R_j omega_j (unused when Tangential is false)
};

struct ContactForce {
  Vec3 force;         // on i; j gets the opposite
  Vec3 n_cross_ft;    // n x F_t: torque_i -= Ri (n x F_t), torque_j -= Rj (n x F_t)
  double fn_mag;      // |F_n|
  double ft_mag;      // |F_t| after the Coulomb limit
};

// Spring-dashpot with stiffness factor `kscale` and damping factor `gscale`
// (1 and 1 for Hooke; sqrt(delta R_eff) and (delta R_eff)^(1/4) for Hertz).
// The stored tangential history is gscale-weighted: it grows by
// gscale v_t dt and the spring force is -gscale k_t s. For Hooke that is the
// displacement itself; for Hertz the incremental stiffness is still
// k_t sqrt(delta R_eff), but the spring energy k_t |s|^2 / 2 no longer changes
// when delta does at fixed s: with F_t = -k_t sqrt(delta R_eff) s on the
// displacement, a contact whose overlap breathes while it sticks gains energy
// (docs/model.md "Contact law"; tests/test_energy.cpp). With Tangential = false there is no tangential
// force at all: the frictionless fast path (docs/model.md: "no tangential force,
// no torque, no rotation"). The arithmetic of the normal part is identical
// in both instantiations, so the fast path reproduces the general one at
// mu = 0 bit for bit.
template <bool Tangential>
[[gnu::always_inline]] inline ContactForce spring_dashpot(const ContactParams& p, const ContactInput& c, double kscale,
                                                         double gscale, Vec3* shear, bool update_history) {
  ContactForce out{};
  const double r = std::sqrt(c.rsq);
  const double rinv = 1.0 / r;
  const double rsqinv = rinv * rinv;
  const double radsum = c.radi + c.radj;

  // Normal: F_n = kscale k_n delta n - gscale m_eff gamma_n v_n.
  const double vnnr = dot(c.dv, c.del);
  const double damp = c.meff * p.gamma_n * vnnr * rsqinv;
  const double ccel = kscale * (p.kn * (radsum - r) * rinv) - gscale * damp;  // F_n = ccel * r_ij
  out.fn_mag = std::fabs(ccel * r);
  if constexpr (!Tangential) {
    out.force = ccel * c.del;
    return out;
  } else {
    // Tangential contact velocity v_t = v - v_n - (Ri w_i + Rj w_j) x n.
    const Vec3 vn = (vnnr * rsqinv) * c.del;
    const Vec3 vt = c.dv - vn;
    const Vec3 wr = rinv * c.rw;
    const Vec3 vtr = vt - cross(wr, c.del);

    Vec3& s = *shear;
    if (update_history) s += (gscale * p.dt) * vtr;
    const double shrmag2 = norm2(s);  // only compared with 0: no sqrt needed
    if (update_history) {
      // Project s onto the tangent plane: s <- s - (s.n) n.
      const double rsht = dot(s, c.del) * rsqinv;
      s -= rsht * c.del;
    }
    const double kt = gscale * p.kt, gt = gscale * c.meff * p.gamma_t;
    const Vec3 ft_elastic = -1.0 * (kt * s + gt * vtr);
    // Coulomb limit, compared in squares. Written without branches (every
    // term computed, the result selected) so that a batch of contacts runs
    // as one SIMD loop (contact_batch.hpp); the selected values are the same
    // IEEE operations as the branchy form, so every path gives the same bits.
    const double fs2 = norm2(ft_elastic);
    const double fn_limit = p.mu * out.fn_mag;
    const bool sliding = fs2 > fn_limit * fn_limit;  // then fs2 > 0
    const bool stretched = shrmag2 != 0.0;
    const double ratio = fn_limit / std::sqrt(sliding ? fs2 : 1.0);
    // Reset s on the cone so that -k_t s - m_eff gamma_t v_t equals the scaled force.
    // (The quotient is formed unconditionally, then selected: a division
    // under a branch would keep the loop from vectorizing.)
    const double g_over_k_any = c.meff * p.gamma_t / (p.kt > 0.0 ? p.kt : 1.0);
    const double g_over_k = p.kt > 0.0 ? g_over_k_any : 0.0;
    if (update_history) {
      const Vec3 s_on_cone = ratio * (s + g_over_k * vtr) - g_over_k * vtr;
      const bool reset = sliding & stretched;
      s = Vec3{reset ? s_on_cone.x : s.x, reset ? s_on_cone.y : s.y, reset ? s_on_cone.z : s.z};
    }
    // Sliding without a stored displacement (s = 0, only damping): no force.
    const Vec3 ft_on_cone = ratio * ft_elastic;
    const auto pick = [&](double elastic, double on_cone) { return sliding ? (stretched ? on_cone : 0.0) : elastic; };
    const Vec3 ft{pick(ft_elastic.x, ft_on_cone.x), pick(ft_elastic.y, ft_on_cone.y), pick(ft_elastic.z, ft_on_cone.z)};
    const double ft_elastic_mag = std::sqrt(fs2);
    out.ft_mag = sliding ? (stretched ? fn_limit : 0.0) : ft_elastic_mag;
    out.force = ccel * c.del + ft;
    out.n_cross_ft = rinv * cross(c.del, ft);
    return out;
  }
}

}  // namespace granstudy
