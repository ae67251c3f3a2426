// The statistics the claims use, on Boost.Math's distributions (no special
// function written here): seed samples with Student-t errors, Welch's and the
// paired difference, the equivalence test (TOST), chi-square tails, and the
// joint test of fitted parameters with their covariance (docs/reproduction.md
// "How a claim is judged").
#pragma once

#include <vector>

namespace granstudy::report {

// P(X >= x) for X ~ chi-square with k degrees of freedom.
double chi2_survival(double x, int k);
// The chi-square value with P(X <= x) = p, k degrees of freedom.
double chi2_quantile(double p, int k);
// Two-sided p of a standard normal deviate.
double normal_two_sided_p(double sigmas);
// Student's t with `dof` degrees of freedom (fractional: Welch's): the value
// with P(T <= t) = p, and the two-sided p of |T| >= |t|.
double t_quantile(double p, double dof);
double t_two_sided_p(double t, double dof);

// (ours - paper) / sqrt(err_ours^2 + err_paper^2); NaN when both errors are 0 or not finite.
double sigmas_apart(double ours, double err_ours, double paper, double err_paper);

// The joint test: d = ours - paper over k parameters, C = cov_ours + diag(err_paper^2);
// returns d^T C^-1 d (chi-square with k degrees of freedom under the paper's values).
double joint_chi2(const std::vector<double>& ours, const std::vector<double>& cov_ours_row_major,
                  const std::vector<double>& paper, const std::vector<double>& err_paper);

// One quantity over seeds: its mean, sample standard deviation (n - 1) and
// the standard error of the mean, on n - 1 degrees of freedom (sd and se NaN
// below two seeds).
struct SeedSample {
  int n = 0;
  double mean = 0, sd = 0, se = 0;
  double dof() const { return n - 1.0; }
};
SeedSample seed_sample(const std::vector<double>& values);

// An estimate with its standard error and the degrees of freedom of that error.
struct Estimate {
  double value = 0, se = 0, dof = 0;
};
// The two-sided `confidence` interval of an estimate, from Student's t.
struct Interval {
  double lo = 0, hi = 0;
};
Interval t_interval(const Estimate& e, double confidence);

// a - b for independent seeds: Welch's standard error and its Satterthwaite
// degrees of freedom (fractional).
Estimate welch_difference(const SeedSample& a, const SeedSample& b);
// a[i] - b[i] for seeds the protocol pairs (the same seed: the same start and
// bed): the mean difference on n - 1 degrees of freedom. Sizes must agree.
Estimate paired_difference(const std::vector<double>& a, const std::vector<double>& b);
// a - b for two independent estimates (two scales' outcomes): the errors in
// quadrature, Satterthwaite's degrees of freedom.
Estimate estimate_difference(const Estimate& a, const Estimate& b);
// ours - value, where the value has its own standard error `value_err` (a
// paper's stated error, taken as exact: infinitely many degrees of freedom).
Estimate against_value(const SeedSample& ours, double value, double value_err);

// The equivalence test (two one-sided tests) of "the estimate is 0 within
// ±tolerance": equivalent when the 90 % interval lies inside ±tolerance,
// different when the 95 % interval lies wholly outside it, else undecided.
enum class Equivalence { equivalent, different, undecided };
Equivalence equivalence_test(const Estimate& e, double tolerance);

}  // namespace granstudy::report
