// The tests the claims use: a difference in standard errors, the chi-square
// of a curve against points, the joint test of fitted parameters with their
// covariance (docs/reproduction.md "How a claim is judged").
#pragma once

#include <vector>

namespace granstudy::report {

// P(X >= x) for X ~ chi-square with k degrees of freedom (the regularized
// upper incomplete gamma function Q(k/2, x/2)).
double chi2_survival(double x, int k);
// Two-sided p of a standard normal deviate.
double normal_two_sided_p(double sigmas);

// (ours - paper) / sqrt(err_ours^2 + err_paper^2); NaN when both errors are 0 or not finite.
double sigmas_apart(double ours, double err_ours, double paper, double err_paper);

// The joint test: d = ours - paper over k parameters, C = cov_ours + diag(err_paper^2);
// returns d^T C^-1 d (chi-square with k degrees of freedom under the paper's values).
double joint_chi2(const std::vector<double>& ours, const std::vector<double>& cov_ours_row_major,
                  const std::vector<double>& paper, const std::vector<double>& err_paper);

}  // namespace granstudy::report
