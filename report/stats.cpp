#include "report/stats.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granstudy::report {

namespace {

// P(a, x) by its series (x < a + 1) and Q(a, x) by Lentz's continued fraction
// otherwise: both converge fast in their halves.
double lower_series(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

double upper_fraction(double a, double x) {
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

}  // namespace

double chi2_survival(double x, int k) {
  if (k <= 0) throw std::invalid_argument("chi-square needs k >= 1");
  if (!(x > 0)) return 1.0;
  const double a = 0.5 * k, h = 0.5 * x;
  return h < a + 1.0 ? 1.0 - lower_series(a, h) : upper_fraction(a, h);
}

double normal_two_sided_p(double sigmas) { return std::erfc(std::abs(sigmas) / std::sqrt(2.0)); }

double sigmas_apart(double ours, double err_ours, double paper, double err_paper) {
  double v = 0;
  if (std::isfinite(err_ours)) v += err_ours * err_ours;
  if (std::isfinite(err_paper)) v += err_paper * err_paper;
  if (!(v > 0)) return std::numeric_limits<double>::quiet_NaN();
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

}  // namespace granstudy::report
