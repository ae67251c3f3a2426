// The coefficient of restitution eps and the normal damping gamma_n of each
// contact law (docs/model.md "Restitution, collision time, timestep").
//
// Hooke: m_eff delta'' = -k_n delta - m_eff gamma_n delta' has the closed
// form below; eps does not depend on the impact velocity.
//
// Hertz: m_eff delta'' = -k_n sqrt(R_eff delta) delta
//                        - m_eff gamma_n (R_eff delta)^(1/4) delta'
// (the damping of Tsuji et al. 1992, not LAMMPS gran/hertz/history's
// sqrt(R_eff delta)). With delta = X x, t = (X / v_0) s and
// X = (m_eff v_0^2 / (k_n sqrt(R_eff)))^(2/5) it becomes
//   x'' = -x^(3/2) - beta x^(1/4) x',   x(0) = 0, x'(0) = 1,
//   beta = gamma_n sqrt(m_eff / k_n),
// in which neither v_0 nor R_eff appears: eps depends on beta alone, at every
// impact velocity. eps(beta) is that equation integrated (RK4) to the end of
// the contact; gamma_n(eps) inverts it by bisection.
#pragma once

namespace granstudy {

// Hooke: gamma_n = 2 sqrt(k_n / m_eff) (-ln eps) / sqrt(pi^2 + ln^2 eps), m_eff = m/2.
double gamma_n_from_eps(double kn, double eps, double m = 1.0);
// Hooke: eps = exp(-gamma_n t_col / 2), t_col = pi (k_n/m_eff - gamma_n^2/4)^(-1/2).
double eps_from_gamma_n(double kn, double gamma_n, double m = 1.0);
double collision_time(double kn, double gamma_n, double m = 1.0);

// Hertz: the restitution of the dimensionless collision above (0 when the
// grains stick, beta above about 2.1).
double hertz_eps_from_beta(double beta);
// Hertz: gamma_n giving restitution eps to two grains of mass m (m_eff = m/2),
// |eps(gamma_n) / eps - 1| < 1e-6.
double hertz_gamma_n_from_eps(double kn, double eps, double m = 1.0);
double hertz_eps_from_gamma_n(double kn, double gamma_n, double m = 1.0);

}  // namespace granstudy
