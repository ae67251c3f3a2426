#include "engine/restitution.hpp"

#include <cmath>
#include <numbers>

namespace granstudy {

double gamma_n_from_eps(double kn, double eps, double m) {
  const double l = std::log(eps);
  return 2.0 * std::sqrt(2.0 * kn / m) * (-l) / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double collision_time(double kn, double gamma_n, double m) {
  return std::numbers::pi / std::sqrt(2.0 * kn / m - gamma_n * gamma_n / 4.0);
}

double eps_from_gamma_n(double kn, double gamma_n, double m) {
  return std::exp(-gamma_n * collision_time(kn, gamma_n, m) / 2.0);
}

double hertz_eps_from_beta(double beta) {
  if (beta <= 0.0) return 1.0;
  // RK4 at h = 2.5e-4 of a contact that lasts about 3.2: eps to ~1e-7
  // (against h = 1e-4 and 1e-5). The overlap is clamped at 0 inside a step
  // that crosses the end of the contact, as the force is zero there.
  constexpr double h = 2.5e-4;
  const auto accel = [beta](double x, double v) {
    const double xp = x > 0.0 ? x : 0.0;
    return -xp * std::sqrt(xp) - beta * std::sqrt(std::sqrt(xp)) * v;
  };
  double x = 0.0, v = 1.0;
  for (int n = 0; n < 400'000; ++n) {  // t < 100: a contact that has not ended by then has stuck
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    const double vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    if (n > 0 && xn <= 0.0) {
      const double f = x / (x - xn);  // where in the step the overlap reached 0
      return -(v + f * (vn - v));
    }
    if (n > 0 && vn >= 0.0 && v < 0.0) return 0.0;  // came to rest inside the contact: stuck
    x = xn;
    v = vn;
  }
  return 0.0;
}

double hertz_eps_from_gamma_n(double kn, double gamma_n, double m) {
  return hertz_eps_from_beta(gamma_n * std::sqrt(0.5 * m / kn));
}

double hertz_gamma_n_from_eps(double kn, double eps, double m) {
  // eps(beta) falls from 1 at beta = 0 to 0 near beta = 2.1: bisect.
  double lo = 0.0, hi = 2.5;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (hertz_eps_from_beta(mid) > eps ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) / std::sqrt(0.5 * m / kn);
}

}  // namespace granstudy
