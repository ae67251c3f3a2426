// The judges of the claims table (report/claims.cpp) and the helpers of the
// policy they share (docs/reproduction.md "How a claim is judged"): internal to
// report/, one file per family of figures (judges_packing.cpp: figures 1–5 and 8;
// judges_hard_sphere.cpp: 6 and 7; judges_preparation.cpp: 9, the flow arrest,
// the method) over judging_policy.cpp.
#pragma once

#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "report/analysis.hpp"
#include "report/claims.hpp"
#include "report/stats.hpp"

namespace granstudy::report::judging {

using nlohmann::json;

// Tolerances and sets fixed in the table (docs/reproduction.md "How a claim is judged").
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kSaturationTolerance[2] = {0.02, 0.001};  // z, φᶠ
inline constexpr double kHistogramTolerance = 0.005;
inline const std::vector<std::pair<double, double>> kFrictionalSets = {{0.5, 0.88}, {0.5, 0.5}, {0.5, 0.26}, {10.0, 0.26}};

// --- the policy (judging_policy.cpp) ---
// Rule g: a statement about several sets holds in every one. Each part's
// outcome is added with its name; the whole is not reproduced if one part is
// not, open if one is open, else reproduced (not run without any part).
struct EveryPart {
  std::vector<const Job*> jobs;
  std::string ours, tests;
  bool open = false, different = false, any = false;
  std::vector<std::string> absent;  // parts the claim names with no jobs at this scale
  void add(const std::string& name, const Outcome& part, const std::vector<const Job*>& part_jobs,
           const std::string& ours_text = "");
  void add_absent(const std::string& name) { absent.push_back(name); }
  Outcome outcome(const std::string& what, const std::string& ours_head = "") const;
};
std::string pm(double v, double e, int digits);
Outcome not_run(const std::string& what);
// A claim over several parts (points, μ, sets) with some run and others not at
// a scale (the paper's, while its studies run): open unless a part run
// already refutes it, and marked parts_missing; the note names the parts.
void mark_parts_not_run(Outcome& o, const std::vector<std::string>& absent);
Verdict by(bool ok);
std::string num(double v, int digits);
std::string dof_text(double dof);
std::string interval_text(const Interval& i, int digits);
Outcome agree(const Point& p, double paper, double paper_err, int digits, const std::string& what);
bool paired_by_seed(const Point& a, const Point& b);
Estimate difference_of(const Point& a, const Point& b, bool& paired);
Verdict by_equivalence(const Estimate& e, double tolerance);
std::string equivalence_text(const Estimate& e, double tolerance, int digits);
Outcome difference(const Point& a, const Point& b, double tolerance, int digits, const std::string& what,
                   const std::string& label);
Estimate from_fit(double value, double err);
json fig2_scene(double mu, double eps);
Point z_at(const Data& d, const json& where);
Point phi_at(const Data& d, const json& where);
const std::vector<std::pair<double, double>>& figure7_sets();
json arrested();
std::vector<const Job*> not_arrested_by_seed(const Data& d);
std::string arrest_count(const Data& d);
Outcome with_arrest_count(const Data& d, Outcome o);
Outcome histograms_equal(const std::vector<const Job*>& a, const std::vector<const Job*>& b, const std::string& kind,
                         const std::string& x_name, const std::string& label, double tolerance);
Outcome within_range(const std::vector<std::pair<std::string, Point>>& points, double lo, double hi, int digits,
                     const std::string& unit, const std::string& what);

// --- figures 1–5 and 8 (judges_packing.cpp) ---
Outcome z_frictionless(const Data& d, double eps);
Outcome saturation(const Data& d, double eps, bool phi);
Outcome two_contacts(const Data& d);
Outcome fewer_high_z(const Data& d);
Outcome shape_kept(const Data& d);
Outcome split_peak(const Data& d);
Outcome peaks_weaken(const Data& d);
Outcome few_sliding(const Data& d);
Outcome force_ratio_collapse(const Data& d);
Outcome no_sudden_drop(const Data& d);
Outcome phi_falls(const Data& d);
Outcome random_close_packing(const Data& d);
Outcome lower_eps_lower_z(const Data& d);
Outcome figure1_phi(const Data& d);

// --- figures 6 and 7 (judges_hard_sphere.cpp) ---
Outcome near_contact_exponent(const Data& d, double mu, double kn);
double stiffest(const std::map<double, Point>& pts);
Outcome stiff_near_contact_exponent(const Data& d, double mu);
std::string approach_text(const Approach& a);
Outcome frictionless_limit(const Data& d, bool pooled);
Outcome frictionless_limit_with_sensitivity(const Data& d);
Outcome isostatic_limit(const Data& d);
Outcome exponent_identity(const Data& d);
Outcome hyperstatic(const Data& d, double mu, double eps);
Outcome frictional_exponent(const Data& d);
Outcome slower_than_frictionless(const Data& d);
Outcome limits_vary(const Data& d);
Outcome stiffest_overlaps(const Data& d);
Outcome frictional_identity_fails(const Data& d);

// --- figure 9, the flow arrest, the method (judges_preparation.cpp) ---
Outcome flow_arrests(const Data& d);
Outcome fig9_fit(const Data& d);
Outcome dilute_denser(const Data& d);
Outcome extrapolated_not_isostatic(const Data& d);
Outcome same_packing(const Data& d, const json& change, const std::string& what);
Outcome hertz_conclusion(const Data& d);
Outcome time_step(const Data& d);
Outcome run_length(const Data& d);
Outcome run_length_stiff(const Data& d);
Outcome frictionless_any_history(const Data& d);
Outcome hertz_harder_to_drain(const Data& d);
Outcome arrested_zeta_like_poured(const Data& d);

}  // namespace granstudy::report::judging
