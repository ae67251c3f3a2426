// The measurements the claims and the report's figures share, each from
// per-seed rows: the paper's scene, a selection's scale, P(z) and g(r)
// features per job, the hard-sphere approach of figure 7 and figure 9's fit.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "report/data.hpp"

namespace granstudy::report {

// The scene of fig2 and fig7_tall at our scale (docs/reproduction.md):
// N = 5000 in 10 d × 10 d, φⁱ = 0.13, Hooke, poured from rest, no incline,
// bulk 4 d from bed and surface, dt_factor 0.05, skin 0.1, a KE check every
// 1000 steps; `extra` adds or replaces keys.
Where scene(const Where& extra);
// Figure 9's: the scene at μ = 0.5, ε = 0.88, k_n = 2·10⁵ with φⁱ free.
Where fig9_scene();

// "N = 5000 in 10 d × 10 d, pile 42 d, 2–4 seeds a point (fig2, fig7_tall); the paper: ..."
std::string scale_of(const std::vector<const Job*>& jobs);

double coordination_number(const Job& j);
double phi_final(const Job& j);
double grains_with_two_contacts(const Job& j);  // P(z = 2) n_bulk
double share_z_at_least_8(const Job& j);        // sum of P(z) over z >= 8
double width_of_pz(const Job& j);               // standard deviation of P(z)
double g_at_root3_peak(const Job& j);           // the largest g(r) over 1.65 d <= r <= 1.80 d
// g = A h^-alpha over lo <= h <= hi (bin centres, g > 0; NaN with fewer than 3 bins).
double near_contact_alpha(const Job& j, double lo, double hi);

struct SplitPeak {
  bool both = false;
  double r1 = 0, r2 = 0;  // where the sub-peaks are
};
// The seed-mean g(r) has a local maximum inside 1.65–1.80 d and inside 1.93–2.07 d.
SplitPeak split_second_peak(const std::vector<const Job*>& jobs);

struct Histogram {
  std::vector<double> x, mean, err;  // bin centres; mean and standard error over seeds
  // For a histogram of fractions of each job's bulk contacts: the counting
  // (multinomial) error of each bin's mean over the contacts of all seeds,
  // sqrt(p (1 - p) / M), M the contacts counted (0 where no job says M).
  std::vector<double> counting_err;
  int seeds = 0;
};
Histogram mean_histogram(const std::vector<const Job*>& jobs, const std::string& kind);

// Figure 7's z = z_∞ + a k^-α over a set's points with two seeds or more.
struct Approach {
  std::vector<std::array<double, 3>> pts;  // k_n, z, the weight's error
  double z_inf = 0, z_inf_err = 0, a = 0, alpha = 0, alpha_err = 0;
  double alpha_lo = 0, alpha_hi = 0;
  bool bounded_lo = false, bounded_hi = false, constrained = false;
  std::vector<double> cov_z_alpha;  // 2 x 2
  double paper_curve_chi2 = 0;      // z_∞ = 6.01, α = 0.498, a at its best
  double paper_curve_a = 0;
  double delta_chi2_quarter = 0;    // α = 1/4 in the exponent's profile
  double k_max = 0;
  int points = 0;
  std::string scale;
  std::vector<const Job*> jobs;  // every job of the points fitted
};
// At least four points with two seeds each, else nothing. pooled: the seed
// scatter pooled over the series (fit.hpp pooled_seed_errors), else each
// point's own standard error.
std::optional<Approach> hard_sphere_approach(const Data& d, double mu, double eps, bool pooled);

// Figure 9: φᶠ = A + B exp(-C φⁱ).
struct PhiFit {
  std::vector<std::array<double, 3>> pts;  // φⁱ, φᶠ, the weight's error
  double A = 0, B = 0, C = 0, A_err = 0, B_err = 0, C_err = 0;
  std::vector<double> cov;  // 3 x 3
  double paper_curve_chi2 = 0, largest_gap = 0;
  int points = 0;
  std::string scale;
};
std::optional<PhiFit> packing_against_phi_i(const Data& d, bool pooled);

// z(φⁱ) on a weighted line, at φⁱ = φᶠ(φⁱ) of the fit above.
struct Extrapolation {
  double phi = 0, z = 0, z_err = 0, phi_i_max = 0;
  int points = 0;
  std::string scale;
};
std::optional<Extrapolation> z_extrapolated_to_phi_f(const Data& d, bool densest_half);

std::string fmt3(double x);
std::string fmt_g(double x);
std::string fmt_e(double x);  // 2·10⁵, 6.3·10⁷
std::string fmt_p(double p);  // 0.21, 2.0·10⁻⁴

}  // namespace granstudy::report
