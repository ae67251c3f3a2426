#include "figures/fit.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace granstudy::figures {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> weights(const std::vector<double>& sigma, std::size_t n) {
  std::vector<double> w(n, 1.0);
  if (sigma.size() == n)
    for (std::size_t i = 0; i < n; ++i) w[i] = sigma[i] > 0 && std::isfinite(sigma[i]) ? 1.0 / (sigma[i] * sigma[i]) : 1.0;
  return w;
}

void set_errors(Fit& fit, const Eigen::MatrixXd& JtWJ) {
  const auto np = static_cast<std::size_t>(JtWJ.rows());
  fit.error.assign(np, kNaN);
  if (fit.dof <= 0) return;
  const Eigen::MatrixXd cov = JtWJ.inverse() * (fit.chi2 / fit.dof);
  fit.covariance.resize(np * np);
  for (std::size_t r = 0; r < np; ++r)
    for (std::size_t c = 0; c < np; ++c)
      fit.covariance[r * np + c] = cov(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  for (std::size_t k = 0; k < np; ++k) {
    const double v = cov(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
    fit.error[k] = v >= 0 ? std::sqrt(v) : kNaN;
  }
}

}  // namespace

Fit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  if (x.size() != y.size() || x.size() < 2) throw std::invalid_argument("power-law fit needs >= 2 points");
  const std::size_t n = x.size();
  const auto w = weights(sigma, n);
  // ln y = ln A - alpha ln x; the error of ln y is sigma_y / y.
  Eigen::MatrixXd J(static_cast<Eigen::Index>(n), 2);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n)), W(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (x[i] <= 0 || y[i] <= 0) throw std::invalid_argument("power-law fit needs positive x and y");
    const auto r = static_cast<Eigen::Index>(i);
    J(r, 0) = -std::log(x[i]);
    J(r, 1) = 1.0;
    b(r) = std::log(y[i]);
    W(r) = sigma.size() == n ? w[i] * y[i] * y[i] : 1.0;
  }
  const Eigen::MatrixXd JtWJ = J.transpose() * W.asDiagonal() * J;
  const Eigen::VectorXd p = JtWJ.ldlt().solve(J.transpose() * W.asDiagonal() * b);
  Fit fit;
  fit.value = {p(0), std::exp(p(1))};
  const Eigen::VectorXd res = b - J * p;
  fit.chi2 = res.dot(W.asDiagonal() * res);
  fit.dof = static_cast<int>(n) - 2;
  set_errors(fit, JtWJ);
  if (fit.error.size() == 2) fit.error[1] *= fit.value[1];  // d A = A d(ln A)
  fit.converged = true;
  return fit;
}

Fit levenberg_marquardt(const Model& f, const Gradient& grad, const std::vector<double>& x,
                        const std::vector<double>& y, const std::vector<double>& sigma, std::vector<double> p) {
  const std::size_t n = x.size(), np = p.size();
  if (y.size() != n || n < np) throw std::invalid_argument("fit needs at least as many points as parameters");
  const auto w = weights(sigma, n);
  auto chi2_of = [&](const std::vector<double>& q) {
    double c = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = y[i] - f(x[i], q);
      c += w[i] * r * r;
    }
    return c;
  };
  auto normal = [&](const std::vector<double>& q, Eigen::MatrixXd& A, Eigen::VectorXd& g) {
    A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(np));
    g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(np));
    for (std::size_t i = 0; i < n; ++i) {
      const auto gi = grad(x[i], q);
      const double r = y[i] - f(x[i], q);
      for (std::size_t a = 0; a < np; ++a) {
        g(static_cast<Eigen::Index>(a)) += w[i] * r * gi[a];
        for (std::size_t b = 0; b < np; ++b)
          A(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) += w[i] * gi[a] * gi[b];
      }
    }
  };
  Fit fit;
  double lambda = 1e-3, chi2 = chi2_of(p);
  Eigen::MatrixXd A;
  Eigen::VectorXd g;
  for (int it = 0; it < 500; ++it) {
    normal(p, A, g);
    Eigen::MatrixXd Ad = A;
    for (Eigen::Index k = 0; k < Ad.rows(); ++k) Ad(k, k) *= 1.0 + lambda;
    const Eigen::VectorXd step = Ad.ldlt().solve(g);
    std::vector<double> q = p;
    for (std::size_t k = 0; k < np; ++k) q[k] += step(static_cast<Eigen::Index>(k));
    const double c = chi2_of(q);
    if (std::isfinite(c) && c < chi2) {
      const bool small = chi2 - c < 1e-14 * (1 + chi2) && step.norm() < 1e-10 * (1 + Eigen::Map<Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(np)).norm());
      p = q;
      chi2 = c;
      lambda = std::max(lambda / 10, 1e-12);
      if (small) { fit.converged = true; break; }
    } else {
      lambda *= 10;
      if (lambda > 1e12) { fit.converged = true; break; }  // no downhill step left: a minimum
    }
  }
  normal(p, A, g);
  fit.value = p;
  fit.chi2 = chi2;
  fit.dof = static_cast<int>(n) - static_cast<int>(np);
  set_errors(fit, A);
  return fit;
}

Fit fit_hard_sphere_approach(const std::vector<double>& k, const std::vector<double>& z,
                             const std::vector<double>& sigma) {
  // Fit in u = ln k to keep the problem well scaled: z = z_inf + a exp(-alpha u).
  std::vector<double> u(k.size());
  for (std::size_t i = 0; i < k.size(); ++i) u[i] = std::log(k[i]);
  auto f = [](double x, const std::vector<double>& p) { return p[0] + p[1] * std::exp(-p[2] * x); };
  auto g = [](double x, const std::vector<double>& p) {
    const double e = std::exp(-p[2] * x);
    return std::vector<double>{1.0, e, -p[1] * x * e};
  };
  // Start: alpha = 0.5, z_inf = last value minus a little, a from the first point.
  const double z_last = z.back();
  double best_chi = std::numeric_limits<double>::infinity();
  Fit best;
  for (double a0 : {0.25, 0.5, 1.0}) {
    std::vector<double> p0{z_last - 0.01, 0.0, a0};
    p0[1] = (z.front() - p0[0]) / std::exp(-a0 * u.front());
    Fit fit = levenberg_marquardt(f, g, u, z, sigma, p0);
    if (best.value.empty() || fit.chi2 < best_chi) {  // (a NaN chi2 still gives a fit, never none)
      best_chi = fit.chi2;
      best = fit;
    }
  }
  return best;
}

double hard_sphere_chi2(const std::vector<double>& k, const std::vector<double>& z, const std::vector<double>& sigma,
                        double z_inf, double alpha, double* a) {
  const auto w = weights(sigma, k.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double x = std::pow(k[i], -alpha);
    sxy += w[i] * x * (z[i] - z_inf);
    sxx += w[i] * x * x;
  }
  const double best_a = sxx > 0 ? sxy / sxx : 0.0;
  if (a) *a = best_a;
  double c = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double r = z[i] - z_inf - best_a * std::pow(k[i], -alpha);
    c += w[i] * r * r;
  }
  return c;
}

FixedExponentFit fit_hard_sphere_fixed_exponent(const std::vector<double>& k, const std::vector<double>& z,
                                                const std::vector<double>& sigma, double alpha) {
  if (k.size() != z.size() || k.size() < 2) throw std::invalid_argument("a fixed-exponent fit needs >= 2 points");
  const auto w = weights(sigma, k.size());
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (std::size_t i = 0; i < k.size(); ++i) {
    const double x = std::pow(k[i], -alpha);
    S += w[i];
    Sx += w[i] * x;
    Sy += w[i] * z[i];
    Sxx += w[i] * x * x;
    Sxy += w[i] * x * z[i];
  }
  FixedExponentFit r;
  r.alpha = alpha;
  const double det = S * Sxx - Sx * Sx;
  if (det > 0) {
    r.z_inf = (Sxx * Sy - Sx * Sxy) / det;
    r.a = (S * Sxy - Sx * Sy) / det;
    r.z_inf_err = std::sqrt(Sxx / det);  // the covariance (X^T W X)^-1
    r.a_err = std::sqrt(S / det);
  } else {  // every k the same: only the mean is known
    r.z_inf = Sy / S;
    r.z_inf_err = r.a_err = kNaN;
  }
  r.chi2 = hard_sphere_chi2(k, z, sigma, r.z_inf, alpha);
  return r;
}

double hard_sphere_profile_chi2(const std::vector<double>& k, const std::vector<double>& z,
                                const std::vector<double>& sigma, double alpha, double* z_inf) {
  // z = z_inf + a x with x = k^-alpha: a straight line in x.
  const FixedExponentFit f = fit_hard_sphere_fixed_exponent(k, z, sigma, alpha);
  if (z_inf) *z_inf = f.z_inf;
  return f.chi2;
}

ExponentInterval hard_sphere_exponent_interval(const std::vector<double>& k, const std::vector<double>& z,
                                               const std::vector<double>& sigma, double delta) {
  if (k.size() != z.size() || k.size() < 3) throw std::invalid_argument("exponent interval needs >= 3 points");
  // The profile on a fine grid (it can have more than one minimum), then
  // each crossing of chi2_min + delta refined by bisection.
  constexpr double kMax = 5.0;
  constexpr int kGrid = 5000;
  auto chi = [&](double al) { return hard_sphere_profile_chi2(k, z, sigma, al); };
  std::vector<double> c(kGrid + 1);
  int best = 1;
  for (int g = 1; g <= kGrid; ++g) {
    c[static_cast<std::size_t>(g)] = chi(kMax * g / kGrid);
    if (c[static_cast<std::size_t>(g)] < c[static_cast<std::size_t>(best)]) best = g;
  }
  // Refine the minimum by golden-section search between the grid neighbours.
  double lo = kMax * std::max(best - 1, 1) / kGrid, hi = kMax * std::min(best + 1, kGrid) / kGrid;
  for (int it = 0; it < 100; ++it) {
    const double m1 = lo + (hi - lo) * 0.381966, m2 = hi - (hi - lo) * 0.381966;
    if (chi(m1) < chi(m2)) hi = m2;
    else lo = m1;
  }
  ExponentInterval r;
  r.best = 0.5 * (lo + hi);
  r.chi2_min = chi(r.best);
  const double level = r.chi2_min + delta;
  auto crossing = [&](double inside, double outside) {
    for (int it = 0; it < 100; ++it) {
      const double m = 0.5 * (inside + outside);
      (chi(m) <= level ? inside : outside) = m;
    }
    return 0.5 * (inside + outside);
  };
  r.lo = kMax / kGrid;
  for (int g = best - 1; g >= 1; --g)
    if (c[static_cast<std::size_t>(g)] > level) {
      r.lo = crossing(kMax * (g + 1) / kGrid, kMax * g / kGrid);
      r.bounded_lo = true;
      break;
    }
  r.hi = kMax;
  for (int g = best + 1; g <= kGrid; ++g)
    if (c[static_cast<std::size_t>(g)] > level) {
      r.hi = crossing(kMax * (g - 1) / kGrid, kMax * g / kGrid);
      r.bounded_hi = true;
      break;
    }
  return r;
}

std::vector<double> pooled_seed_errors(const std::vector<double>& stderr_, const std::vector<double>& seeds) {
  double sum = 0, dof = 0;
  for (std::size_t i = 0; i < stderr_.size(); ++i)
    if (stderr_[i] > 0 && std::isfinite(stderr_[i]) && seeds[i] > 1) {
      sum += (seeds[i] - 1) * seeds[i] * stderr_[i] * stderr_[i];
      dof += seeds[i] - 1;
    }
  const double sd = dof > 0 ? std::sqrt(sum / dof) : 0.0;
  std::vector<double> e(stderr_.size());
  for (std::size_t i = 0; i < e.size(); ++i) e[i] = seeds[i] > 0 ? sd / std::sqrt(seeds[i]) : 0.0;
  return e;
}

Fit fit_exp_decay(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  auto f = [](double t, const std::vector<double>& p) { return p[0] + p[1] * std::exp(-p[2] * t); };
  auto g = [](double t, const std::vector<double>& p) {
    const double e = std::exp(-p[2] * t);
    return std::vector<double>{1.0, e, -p[1] * t * e};
  };
  double best_chi = std::numeric_limits<double>::infinity();
  Fit best;
  for (double c0 : {1.0, 4.0, 10.0}) {
    std::vector<double> p0{y.back(), y.front() - y.back(), c0};
    Fit fit = levenberg_marquardt(f, g, x, y, sigma, p0);
    if (best.value.empty() || fit.chi2 < best_chi) {  // (a NaN chi2 still gives a fit, never none)
      best_chi = fit.chi2;
      best = fit;
    }
  }
  return best;
}

std::string describe(const Fit& f, const std::vector<std::string>& names) {
  std::string s;
  char buf[128];
  for (std::size_t k = 0; k < f.value.size() && k < names.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%s%s = %.4g +- %.2g", k ? ", " : "", names[k].c_str(), f.value[k], f.error[k]);
    s += buf;
  }
  std::snprintf(buf, sizeof buf, " (chi2/dof = %.3g/%d)", f.chi2, f.dof);
  return s + buf;
}

}  // namespace granstudy::figures
