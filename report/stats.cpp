#include "report/stats.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granstudy::report {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

double chi2_survival(double x, int k) {
  if (k <= 0) throw std::invalid_argument("chi-square needs k >= 1");
  if (std::isnan(x)) return kNaN;
  if (!(x > 0)) return 1.0;
  if (std::isinf(x)) return 0.0;
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared_distribution<double>(k), x));
}

double chi2_quantile(double p, int k) {
  if (k <= 0) throw std::invalid_argument("chi-square needs k >= 1");
  return boost::math::quantile(boost::math::chi_squared_distribution<double>(k), p);
}

double normal_two_sided_p(double sigmas) {
  if (std::isnan(sigmas)) return kNaN;
  if (std::isinf(sigmas)) return 0.0;
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(), std::abs(sigmas)));
}

double t_quantile(double p, double dof) {
  if (!(dof > 0)) return kNaN;
  if (std::isinf(dof)) return boost::math::quantile(boost::math::normal_distribution<double>(), p);
  return boost::math::quantile(boost::math::students_t_distribution<double>(dof), p);
}

double t_two_sided_p(double t, double dof) {
  if (!(dof > 0) || std::isnan(t)) return kNaN;
  if (std::isinf(t)) return 0.0;
  if (std::isinf(dof)) return normal_two_sided_p(t);
  return 2.0 * boost::math::cdf(boost::math::complement(boost::math::students_t_distribution<double>(dof), std::abs(t)));
}

double sigmas_apart(double ours, double err_ours, double paper, double err_paper) {
  double v = 0;
  if (std::isfinite(err_ours)) v += err_ours * err_ours;
  if (std::isfinite(err_paper)) v += err_paper * err_paper;
  if (!(v > 0)) return kNaN;
  return (ours - paper) / std::sqrt(v);
}

double joint_chi2(const std::vector<double>& ours, const std::vector<double>& cov, const std::vector<double>& paper,
                  const std::vector<double>& err_paper) {
  const auto k = static_cast<Eigen::Index>(ours.size());
  if (paper.size() != ours.size() || err_paper.size() != ours.size() || cov.size() != ours.size() * ours.size())
    throw std::invalid_argument("joint test: sizes differ");
  Eigen::MatrixXd C(k, k);
  Eigen::VectorXd d(k);
  for (Eigen::Index r = 0; r < k; ++r) {
    d(r) = ours[static_cast<std::size_t>(r)] - paper[static_cast<std::size_t>(r)];
    for (Eigen::Index c = 0; c < k; ++c) C(r, c) = cov[static_cast<std::size_t>(r * k + c)];
    C(r, r) += err_paper[static_cast<std::size_t>(r)] * err_paper[static_cast<std::size_t>(r)];
  }
  return d.dot(C.ldlt().solve(d));
}

SeedSample seed_sample(const std::vector<double>& values) {
  SeedSample s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) {
    s.mean = s.sd = s.se = kNaN;
    return s;
  }
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.sd = s.se = kNaN;
    return s;
  }
  double sq = 0;
  for (double v : values) sq += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(sq / (s.n - 1));
  s.se = s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

Interval t_interval(const Estimate& e, double confidence) {
  const double half = t_quantile(0.5 + 0.5 * confidence, e.dof) * e.se;
  return {e.value - half, e.value + half};
}

Estimate welch_difference(const SeedSample& a, const SeedSample& b) {
  Estimate e;
  e.value = a.mean - b.mean;
  const double va = a.se * a.se, vb = b.se * b.se;
  e.se = std::sqrt(va + vb);
  // Welch–Satterthwaite: (va + vb)^2 / (va^2 / (na - 1) + vb^2 / (nb - 1)).
  const double denom = (a.n > 1 ? va * va / a.dof() : kNaN) + (b.n > 1 ? vb * vb / b.dof() : kNaN);
  e.dof = denom > 0 ? (va + vb) * (va + vb) / denom : (a.n > 1 && b.n > 1 ? a.dof() + b.dof() : kNaN);
  return e;
}

Estimate paired_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("paired difference: the two sides hold different seeds");
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const SeedSample s = seed_sample(d);
  return {s.mean, s.se, s.dof()};
}

Estimate estimate_difference(const Estimate& a, const Estimate& b) {
  const double va = a.se * a.se, vb = b.se * b.se;
  Estimate e{a.value - b.value, std::sqrt(va + vb), 0};
  const double den = (std::isinf(a.dof) ? 0 : va * va / a.dof) + (std::isinf(b.dof) ? 0 : vb * vb / b.dof);
  e.dof = den > 0 ? (va + vb) * (va + vb) / den : INFINITY;
  return e;
}

Estimate against_value(const SeedSample& ours, double value, double value_err) {
  Estimate e;
  e.value = ours.mean - value;
  const double vo = ours.se * ours.se, vp = std::isfinite(value_err) ? value_err * value_err : 0.0;
  e.se = std::sqrt(vo + vp);
  // The value's error counts as exact (infinite dof): Satterthwaite with one term.
  e.dof = ours.n > 1 && vo > 0 ? (vo + vp) * (vo + vp) / (vo * vo / ours.dof()) : (vp > 0 ? INFINITY : kNaN);
  return e;
}

Equivalence equivalence_test(const Estimate& e, double tolerance) {
  if (!(tolerance > 0) || !std::isfinite(e.value) || !(e.se >= 0) || !(e.dof > 0)) return Equivalence::undecided;
  const Interval i90 = t_interval(e, 0.90), i95 = t_interval(e, 0.95);
  if (i90.lo > -tolerance && i90.hi < tolerance) return Equivalence::equivalent;
  if (i95.lo > tolerance || i95.hi < -tolerance) return Equivalence::different;
  return Equivalence::undecided;
}

}  // namespace granstudy::report
