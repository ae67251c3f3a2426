// The judges of figures 6 and 7: g near contact and the approach to the
// hard-sphere limit, with the overlaps and the exponent identity of §III C.
#include "report/judging.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "figures/fit.hpp"

namespace granstudy::report::judging {

// --- figure 6 --------------------------------------------------------------

Outcome near_contact_exponent(const Data& d, double mu, double kn) {
  const auto jobs = select(d, scene({{"mu", mu}, {"eps", 0.88}, {"kn", kn}}));
  const std::string what = "mu = " + fmt_g(mu) + ", k_n = " + fmt_e(kn);
  if (jobs.empty()) return not_run(what);
  // Rule f: the window is fixed here, 10⁻⁴ ≤ h ≤ 10⁻² (the decades the paper's
  // figure 6 fits), and the verdict is shown in the decade above and the one below.
  const auto in_window = [&](double lo, double hi) {
    return agree(point_of(jobs, [lo, hi](const Job& j) { return near_contact_alpha(j, lo, hi); }), 0.52, 0.03, 2, what);
  };
  Outcome o = in_window(1e-4, 1e-2);
  o.ours = "α = " + o.ours + " (10⁻⁴ ≤ h ≤ 10⁻², mean over seeds)";
  bool depends = false;
  for (const auto& [lo, hi, name] : {std::tuple{1e-3, 1e-1, "10⁻³ ≤ h ≤ 10⁻¹"}, std::tuple{1e-5, 1e-3, "10⁻⁵ ≤ h ≤ 10⁻³"}}) {
    const Outcome other = in_window(lo, hi);
    o.sensitivity.push_back(std::string("fit window ") + name + ": α = " + other.ours + ", " + other.statistic + ": " +
                            to_string(other.verdict));
    depends = depends || other.verdict != o.verdict;
  }
  if (depends && !o.statistic.empty()) o.statistic += "; the verdict depends on the window";
  return o;
}

// "The largest k_n studied" (the paper's 2·10⁹): a series that reaches within
// a decade of it, where Hooke's law at the same forces carries an overlap to
// 2·10⁹. A scale whose stiffest jobs are fig 2's k_n = 2·10⁵ (the paper's,
// whose fig 7 series is studies/fig7_full.json) has not run these claims.
constexpr double kStiffFloor = 2e8;

// The stiffest k_n with at least two done seeds in a series.
double stiffest(const std::map<double, Point>& pts) {
  double k = kNaN;
  for (const auto& [kn, p] : pts)
    if (p.seeds() >= 2) k = kn;
  return k;
}

Outcome stiff_near_contact_exponent(const Data& d, double mu) {
  const auto pts = points_by(select(d, scene({{"mu", mu}, {"eps", 0.88}})), "kn", coordination_number);
  const double k = stiffest(pts);
  if (!(k >= kStiffFloor))
    return not_run("fig7_tall, mu = " + fmt_g(mu) + ": no k_n ≥ 2·10⁸ with two seeds at this scale");
  Outcome o = near_contact_exponent(d, mu, k);
  o.note = "at the stiffest k_n with two seeds, " + fmt_e(k);
  return o;
}

// --- figure 7 --------------------------------------------------------------

std::string approach_text(const Approach& a) {
  return "z_∞ = " + pm(a.z_inf, a.z_inf_err, 3) + ", α = " + pm(a.alpha, a.alpha_err, 2) + " (Δχ² = 1: " +
         (a.bounded_lo ? "" : "≤ ") + fmt3(a.alpha_lo) + " … " + (a.bounded_hi ? fmt3(a.alpha_hi) : "∞") + ")";
}

Outcome frictionless_limit(const Data& d, bool pooled) {
  const auto a = hard_sphere_approach(d, 0.0, 0.88, pooled);
  if (!a) return not_run("fig7_tall, mu = 0, four k_n with two seeds");
  Outcome o;
  o.ours = approach_text(*a);
  o.scale = a->scale;
  if (!a->constrained) {
    o.verdict = Verdict::open;
    o.note = "the exponent is not bounded by the points";
    return o;
  }
  const double joint = report::joint_chi2({a->z_inf, a->alpha}, a->cov_z_alpha, {6.01, 0.498}, {0.02, 0.002});
  const double p_joint = chi2_survival(joint, 2), p_curve = chi2_survival(a->paper_curve_chi2, a->points - 1);
  o.statistic = "joint (z_∞, α) against (6.01, 0.498): χ² = " + fmt3(joint) + ", p = " + fmt_p(p_joint) +
                "; the paper's curve (ã at its best): χ² = " + fmt3(a->paper_curve_chi2) + " on " +
                std::to_string(a->points - 1) + " dof, p = " + fmt_p(p_curve);
  o.verdict = by(p_joint >= 0.05 && p_curve >= 0.05);
  o.note = std::string("weights: ") + (pooled ? "the seed scatter pooled over the series" : "each point's own seed error");
  return o;
}

Outcome frictionless_limit_with_sensitivity(const Data& d) {
  Outcome o = frictionless_limit(d, true);
  if (o.verdict == Verdict::not_run) return o;
  const Outcome per = frictionless_limit(d, false);
  o.sensitivity.push_back("per-point seed weights: " + per.ours + "; " + per.statistic + ": " + to_string(per.verdict));
  return o;
}

Outcome isostatic_limit(const Data& d) {
  const auto a = hard_sphere_approach(d, 0.0, 0.88, true);
  if (!a) return not_run("fig7_tall, mu = 0");
  Outcome o;
  o.ours = "z_∞ = " + pm(a->z_inf, a->z_inf_err, 3);
  o.scale = a->scale;
  if (!a->constrained) {
    o.verdict = Verdict::open;
    o.note = "the exponent is not bounded by the points";
    return o;
  }
  // "z = 6": equal within the paper's stated error of z_∞ (TOST, the fit's error).
  const Estimate e = from_fit(a->z_inf - 6.0, a->z_inf_err);
  o.statistic = "z_∞ − 6: " + equivalence_text(e, 0.02, 3);
  o.verdict = by_equivalence(e, 0.02);
  const auto per = hard_sphere_approach(d, 0.0, 0.88, false);
  if (per && per->constrained) {
    const Estimate ep = from_fit(per->z_inf - 6.0, per->z_inf_err);
    o.sensitivity.push_back("per-point seed weights: z_∞ = " + pm(per->z_inf, per->z_inf_err, 3) + ", " +
                            equivalence_text(ep, 0.02, 3) + ": " + to_string(by_equivalence(ep, 0.02)));
  }
  return o;
}

Outcome exponent_identity(const Data& d) {
  const auto a = hard_sphere_approach(d, 0.0, 0.88, true);
  if (!a) return not_run("fig7_tall, mu = 0");
  const auto pts = points_by(select(d, scene({{"mu", 0.0}, {"eps", 0.88}})), "kn", coordination_number);
  const double k = stiffest(pts);
  const auto jobs = select(d, scene({{"mu", 0.0}, {"eps", 0.88}, {"kn", k}}));
  const Point g = point_of(jobs, [](const Job& j) { return near_contact_alpha(j, 1e-4, 1e-2); });
  Outcome o;
  const double v = a->alpha + g.mean - 1, e = std::hypot(a->alpha_err, g.stderr_);
  o.ours = "α_n + α − 1 = " + pm(v, e, 2) + " (α_n = " + fmt3(a->alpha) + " from fig 7, α = " + fmt3(g.mean) +
           " from g near contact at k_n = " + fmt_e(k) + ")";
  o.scale = a->scale;
  if (!a->constrained || g.seeds() < 2) {
    o.verdict = Verdict::open;
    o.note = "the exponent is not bounded, or one seed";
    return o;
  }
  // An identity: 0 within the paper's error of α (TOST; the seeds' dof of α).
  const Estimate est{v, e, g.seeds() - 1.0};
  o.statistic = equivalence_text(est, 0.03, 3);
  o.verdict = by_equivalence(est, 0.03);
  return o;
}

Outcome hyperstatic(const Data& d, double mu, double eps) {
  const auto a = hard_sphere_approach(d, mu, eps, true);
  if (!a) return not_run("[mu, eps] = [" + fmt_g(mu) + ", " + fmt_g(eps) + "], four k_n with two seeds");
  Outcome o;
  o.ours = approach_text(*a);
  o.scale = a->scale;
  if (!a->constrained) {
    o.verdict = Verdict::open;
    o.note = "the exponent is not bounded by the points (k_n to " + fmt_e(a->k_max) + "): no z_∞ yet";
    return o;
  }
  const Interval i = t_interval(from_fit(a->z_inf - 4.0, a->z_inf_err), 0.95);
  o.statistic = "z_∞ − 4: 95 % interval " + interval_text(i, 3) + " (the fit's error)";
  o.verdict = by(i.lo > 0);
  return o;
}


Outcome frictional_exponent(const Data& d) {
  Outcome o;
  double total = 0;
  int sets = 0;
  std::string open, parts;
  std::vector<const Job*> all;
  for (const auto& [mu, eps] : kFrictionalSets) {
    const auto a = hard_sphere_approach(d, mu, eps, true);
    if (!a) continue;
    std::string name = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
    name += fmt_g(mu) + ", " + fmt_g(eps) + "]";
    if (!parts.empty()) parts += "; ";
    parts += name + ": α = " + fmt3(a->alpha) + ", Δχ²(¼) = " + fmt3(a->delta_chi2_quarter);
    if (!a->constrained) open += (open.empty() ? "" : ", ") + name;
    total += a->delta_chi2_quarter;
    ++sets;
    all.insert(all.end(), a->jobs.begin(), a->jobs.end());
  }
  o.scale = scale_of(all);
  if (sets == 0) return not_run("fig7_tall, fig7b_tall");
  o.ours = parts;
  const double p = chi2_survival(total, sets);
  o.statistic = "Σ Δχ² = " + fmt3(total) + " on " + std::to_string(sets) + " dof, p = " + fmt_p(p);
  if (!open.empty() || sets < 4) {
    o.verdict = Verdict::open;
    o.note = (open.empty() ? "" : "exponent not bounded for " + open + "; ") + std::to_string(sets) + " of 4 sets fitted";
    return o;
  }
  o.verdict = by(p >= 0.05);
  return o;
}

// Rule g: "a slower approach than without friction" covers every frictional
// set of figure 7b: α_n − α_f above 0 (95 %, the fits' errors) in each.
Outcome slower_than_frictionless(const Data& d) {
  const auto n = hard_sphere_approach(d, 0.0, 0.88, true);
  if (!n) return not_run("fig7_tall, mu = 0");
  Outcome o;
  std::vector<const Job*> all = n->jobs;
  std::string parts, open;
  bool every = true, any = false;
  for (const auto& [mu, eps] : kFrictionalSets) {
    const auto f = hard_sphere_approach(d, mu, eps, true);
    std::string name = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
    name += fmt_g(mu) + ", " + fmt_g(eps) + "]";
    if (!f) {
      open += (open.empty() ? "" : ", ") + name + " not fitted";
      continue;
    }
    any = true;
    all.insert(all.end(), f->jobs.begin(), f->jobs.end());
    const double v = n->alpha - f->alpha, e = std::hypot(n->alpha_err, f->alpha_err);
    const Interval i = t_interval(from_fit(v, e), 0.95);
    parts += (parts.empty() ? "" : "; ") + name + ": α_n − α_f = " + pm(v, e, 2) + ", 95 % " + interval_text(i, 3);
    if (!n->constrained || !f->constrained) open += (open.empty() ? "" : ", ") + name + " exponent not bounded";
    every = every && i.lo > 0;
  }
  if (!any) return not_run("fig7_tall, fig7b_tall");
  o.ours = parts;
  o.scale = scale_of(all);
  o.statistic = every ? "above 0 in every set fitted" : "not above 0 in every set";
  if (!open.empty()) {
    o.verdict = Verdict::open;
    o.note = open;
    return o;
  }
  o.verdict = by(every);
  return o;
}

Outcome limits_vary(const Data& d) {
  // At the stiffest k_n where all four sets have two seeds: z in the order of
  // the caption, each step down: the lower end of its 95 % t-interval above 0.
  std::vector<std::map<double, Point>> sets;
  for (const auto& [mu, eps] : kFrictionalSets)
    sets.push_back(points_by(select(d, scene({{"mu", mu}, {"eps", eps}})), "kn", coordination_number));
  double k = kNaN;
  for (const auto& [kn, p] : sets[0]) {
    bool all = true;
    for (const auto& s : sets) all = all && s.count(kn) && s.at(kn).seeds() >= 2;
    if (all) k = kn;
  }
  if (!std::isfinite(k)) return not_run("fig7b_tall: all four sets at one k_n");
  Outcome o;
  std::vector<const Job*> all;
  double least = std::numeric_limits<double>::infinity();
  std::string text, least_text;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const Point& p = sets[i].at(k);
    all.insert(all.end(), p.jobs.begin(), p.jobs.end());
    text += (i ? ", " : "") + pm(p.mean, p.stderr_, 3);
    if (i > 0) {
      bool paired = false;
      const Estimate e = difference_of(sets[i - 1].at(k), p, paired);
      const Interval iv = t_interval(e, 0.95);
      if (iv.lo < least) {
        least = iv.lo;
        least_text = interval_text(iv, 3) + " (" + dof_text(e.dof) + (paired ? ", paired" : ", Welch") + ")";
      }
    }
  }
  o.ours = "z at k_n = " + fmt_e(k) + ": " + text;
  o.scale = scale_of(all);
  o.statistic = "the step with the lowest 95 % t-interval: " + least_text;
  o.verdict = by(least > 0);
  o.note = "a proxy at finite k_n until every set's z_∞ is bounded";
  return o;
}


Outcome stiffest_overlaps(const Data& d) {
  Outcome o;
  std::vector<const Job*> all;
  std::string text, above;
  std::vector<std::string> absent;
  bool one_seed = false, any = false;
  double largest_max = 0;
  const double bound = std::sqrt(10.0) * 1e-8;
  for (const auto& [mu, eps] : figure7_sets()) {
    const auto pts = points_by(select(d, scene({{"mu", mu}, {"eps", eps}})), "kn", coordination_number);
    if (pts.empty() || pts.rbegin()->first < kStiffFloor) {
      std::string set = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
      set += fmt_g(mu) + ", " + fmt_g(eps) + "]";
      absent.push_back(set);
      continue;
    }
    const double k = pts.rbegin()->first;
    const auto jobs = select(d, scene({{"mu", mu}, {"eps", eps}, {"kn", k}}));
    const Point p = point_of(jobs, [k](const Job& j) { return j.mean_overlap * k / 2e9 * 1e8; });
    any = true;
    all.insert(all.end(), jobs.begin(), jobs.end());
    for (const Job* j : jobs) largest_max = std::max(largest_max, j->max_overlap * k / 2e9);
    std::string name = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
    name += fmt_g(mu) + ", " + fmt_g(eps) + "] from k_n = " + fmt_e(k);
    text += std::string(text.empty() ? "(" : ", (") + pm(p.mean, p.stderr_, 2) + ")·10⁻⁸ (" + name + ")";
    if (p.seeds() < 2) {
      one_seed = true;
      continue;
    }
    const SeedSample s = seed_sample(p.values);
    const Interval i = t_interval({s.mean, s.se, s.dof()}, 0.95);
    if (!(i.hi * 1e-8 < bound)) above += (above.empty() ? "" : ", ") + name + " up to " + fmt3(i.hi) + "·10⁻⁸";
  }
  if (!any) return not_run("fig7_tall, fig7b_tall: no set run at k_n ≥ 2·10⁸ at this scale");
  o.ours = "mean δ/d at k_n = 2·10⁹: " + text;
  o.scale = scale_of(all);
  o.statistic = above.empty() ? "every set's 95 % upper end below √10·10⁻⁸ = 3.16·10⁻⁸"
                              : "95 % upper ends at or above √10·10⁻⁸: " + above;
  o.verdict = one_seed ? Verdict::open : by(above.empty());
  char b[64];
  std::snprintf(b, sizeof b, "%.2g", largest_max);
  o.note = std::string(one_seed ? "one seed at a point: no error yet; " : "") +
           "scaled from the stiffest k_n run (Hooke: δ = F/k_n at the same forces); the largest single overlap, "
           "scaled the same way: " + b + " d";
  mark_parts_not_run(o, absent);
  return o;
}

// "For μ = 0, g(r) is essentially identical to that obtained for random close
// packing (RCP), at volume fraction φᶠ ≈ 0.64": proxy, RCP's signatures that do
// not depend on the bin width: the split second peak's sub-peaks at √3 d and
// 2 d (the seed-mean g(r)'s local maxima, each within ±0.02 d, two bins), and
// φᶠ against Berryman's φ_RCP = 0.64 ± 0.02 (rule a). Their heights are
// singular features (a cusp, a step at 2 d) whose values follow the bins.

Outcome frictional_identity_fails(const Data& d) {
  Outcome o;
  std::vector<const Job*> all;
  std::string parts, unbounded;
  int fails = 0, holds = 0, sets = 0;
  for (const auto& [mu, eps] : kFrictionalSets) {
    const auto a = hard_sphere_approach(d, mu, eps, true);
    if (!a) continue;
    const double k = a->k_max;
    const auto jobs = select(d, scene({{"mu", mu}, {"eps", eps}, {"kn", k}}));
    const Point g = point_of(jobs, [](const Job& j) { return near_contact_alpha(j, 1e-4, 1e-2); });
    ++sets;
    all.insert(all.end(), a->jobs.begin(), a->jobs.end());
    std::string name = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
    name += fmt_g(mu) + ", " + fmt_g(eps) + "]";
    const double v = a->alpha + g.mean - 1, e = std::hypot(a->alpha_err, g.stderr_);
    parts += (parts.empty() ? "" : "; ") + name + ": α_f + α − 1 = " + pm(v, e, 2);
    if (!a->constrained || g.seeds() < 2) {
      unbounded += (unbounded.empty() ? "" : ", ") + name;
      continue;
    }
    const Estimate est{v, e, g.seeds() - 1.0};
    const Equivalence q = equivalence_test(est, 0.03);
    parts += " (" + equivalence_text(est, 0.03, 3) + ")";
    fails += q == Equivalence::different;
    holds += q == Equivalence::equivalent;
  }
  if (sets == 0) return not_run("fig7_tall, fig7b_tall");
  o.ours = parts;
  o.scale = scale_of(all);
  o.statistic = std::to_string(fails) + " of " + std::to_string(sets) + " sets outside ±0.03, " + std::to_string(holds) +
                " inside";
  o.verdict = holds > 0 ? Verdict::not_reproduced
              : fails == static_cast<int>(kFrictionalSets.size()) ? Verdict::reproduced
                                                                  : Verdict::open;
  if (!unbounded.empty()) o.note = "exponent not bounded, or one seed, for " + unbounded;
  if (sets < static_cast<int>(kFrictionalSets.size()))
    o.note += (o.note.empty() ? "" : "; ") + std::to_string(sets) + " of 4 sets fitted";
  return o;
}

// "Fig. 1 (c): final (static) configuration with φᶠ ≈ 0.60" (μ = 0.5, ε =
// 0.88, k_n = 2·10⁵); the text gives 0.61 for the same packings (fig3-phi-frictional).

}  // namespace granstudy::report::judging
