// Least-squares fits used by the figures (Eigen), each returning its
// parameters with standard errors.
//
// Uncertainties: the covariance is (J^T W J)^-1 scaled by the reduced
// chi-square chi^2/dof (as scipy's curve_fit with absolute_sigma = False),
// so they reflect the actual scatter of the points about the model; with
// dof = 0 the errors are reported as NaN.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace granstudy::figures {

struct Fit {
  std::vector<double> value, error;  // parameters and standard errors
  std::vector<double> covariance;    // np x np, row-major, scaled as the errors (empty with dof = 0)
  double chi2 = 0.0;
  int dof = 0;
  bool converged = false;
};

// y = A x^(-alpha) by weighted linear least squares on (ln x, ln y); sigma
// are the errors of y (empty: equal weights). Parameters {alpha, A}.
Fit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma = {});

// z = z_inf + a k^(-alpha) (docs/model.md figure 7). Parameters {z_inf, a, alpha}.
Fit fit_hard_sphere_approach(const std::vector<double>& k, const std::vector<double>& z,
                             const std::vector<double>& sigma = {});

// chi^2 of z = z_inf + a k^(-alpha) with z_inf and alpha given and a at its
// best (weighted linear least squares; sigma absolute, as measured).
// `a` receives that best a when not null.
double hard_sphere_chi2(const std::vector<double>& k, const std::vector<double>& z, const std::vector<double>& sigma,
                        double z_inf, double alpha, double* a = nullptr);
// The same with z_inf at its best too: the profile chi^2 of the exponent.
double hard_sphere_profile_chi2(const std::vector<double>& k, const std::vector<double>& z,
                                const std::vector<double>& sigma, double alpha, double* z_inf = nullptr);

// z = z_inf + a k^(-alpha) with the exponent given: a straight line in
// k^(-alpha), by weighted linear least squares. The errors of z_inf and a are
// those of the points' errors as given (absolute, as the profile interval's;
// sigma empty: equal weights of 1).
struct FixedExponentFit {
  double alpha = 0, z_inf = 0, z_inf_err = 0, a = 0, a_err = 0, chi2 = 0;
};
FixedExponentFit fit_hard_sphere_fixed_exponent(const std::vector<double>& k, const std::vector<double>& z,
                                                const std::vector<double>& sigma, double alpha);

// The exponent's interval where the profile chi^2 is within `delta` (1: one
// standard deviation) of its minimum, with the points' errors taken as they
// are (absolute: not rescaled by chi^2/dof). Searched over 0 < alpha <= 5;
// a side that stays within delta up to the search's end is not bounded.
struct ExponentInterval {
  double best = 0, lo = 0, hi = 0, chi2_min = 0;
  bool bounded_lo = false, bounded_hi = false;
};
ExponentInterval hard_sphere_exponent_interval(const std::vector<double>& k, const std::vector<double>& z,
                                               const std::vector<double>& sigma, double delta = 1.0);

// Each point's standard error from the seed scatter pooled over the series:
// the seed standard deviations sd_i = stderr_i sqrt(n_i) pooled by their
// degrees of freedom n_i - 1, then sd / sqrt(n_i) per point, so that a point
// with more seeds weighs more. With equal n_i this is sqrt(mean stderr_i^2).
// Points without a finite, positive error (one seed) count with their n_i
// but add nothing to the pool; all 0 when no point has one.
std::vector<double> pooled_seed_errors(const std::vector<double>& stderr_, const std::vector<double>& seeds);

// phi = A + B exp(-C x) (docs/model.md figure 9). Parameters {A, B, C}.
Fit fit_exp_decay(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma = {});

// Levenberg-Marquardt for y = f(x; p) with an analytic gradient df/dp.
using Model = std::function<double(double x, const std::vector<double>& p)>;
using Gradient = std::function<std::vector<double>(double x, const std::vector<double>& p)>;
Fit levenberg_marquardt(const Model& f, const Gradient& grad, const std::vector<double>& x,
                        const std::vector<double>& y, const std::vector<double>& sigma, std::vector<double> p0);

std::string describe(const Fit& f, const std::vector<std::string>& names);

}  // namespace granstudy::figures
