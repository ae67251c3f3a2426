// The judges of figures 1–5 and 8: z, φᶠ, P(z), g(r) and the contact forces of the
// poured packings at k_n = 2·10⁵ (fig2's scene). Bars are fixed here and do not move with the numbers.
#include "report/judging.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace granstudy::report::judging {

// --- figures 2 and 3 -------------------------------------------------------

Outcome z_frictionless(const Data& d, double eps) {
  return agree(z_at(d, fig2_scene(0, eps)), 6.144, 0.002, 3, "fig2, mu = 0");
}

// "Saturates for μ ≳ 1": z(10) and z(1) equal within what figures 2 and 3
// resolve (kSaturationTolerance).

Outcome saturation(const Data& d, double eps, bool phi) {
  const auto q = phi ? phi_final : coordination_number;
  const Point a = point_of(select(d, fig2_scene(10, eps)), q), b = point_of(select(d, fig2_scene(1, eps)), q);
  return difference(a, b, kSaturationTolerance[phi ? 1 : 0], phi ? 4 : 3, "fig2, mu = 1 and 10",
                    phi ? "φ(10) − φ(1)" : "z(10) − z(1)");
}

// --- figure 4 --------------------------------------------------------------

Outcome two_contacts(const Data& d) {
  const auto jobs = select(d, fig2_scene(0.5, 0.88));
  if (jobs.empty()) return not_run("fig2, mu = 0.5");
  const Point p = point_of(jobs, grains_with_two_contacts);
  Outcome o;
  o.ours = pm(p.mean, p.stderr_, 1) + " bulk grains with z = 2 per pile";
  o.scale = scale_of(jobs);
  o.statistic = "fewest in a pile: " + std::to_string(static_cast<int>(std::lround(
                    grains_with_two_contacts(**std::min_element(jobs.begin(), jobs.end(), [](const Job* a, const Job* b) {
                      return grains_with_two_contacts(*a) < grains_with_two_contacts(*b);
                    })))));
  bool every = true;
  for (const Job* j : jobs) every = every && grains_with_two_contacts(*j) >= 0.5;
  o.verdict = by(every);
  o.note = "the count grows with the bulk: the paper's piles have about four times our bulk grains";
  // The count a pile holds is the proxy; what compares across scales is the
  // share of the bulk (the finite-size line reads it, not the count).
  const Point share = point_of(jobs, [](const Job& j) {
    return j.n_bulk > 0 ? 1e4 * grains_with_two_contacts(j) / j.n_bulk : 0.0;
  });
  if (share.seeds() >= 2) {
    const SeedSample s = seed_sample(share.values);
    o.estimate = Estimate{s.mean, s.se, s.dof()};
    o.estimate_name = "bulk grains with z = 2 per 10 000";
    o.note += "; per 10 000 bulk grains: " + pm(share.mean, share.stderr_, 2);
  }
  return o;
}

Outcome fewer_high_z(const Data& d) {
  const Point a = point_of(select(d, fig2_scene(0, 0.88)), share_z_at_least_8);
  const Point b = point_of(select(d, fig2_scene(1, 0.88)), share_z_at_least_8);
  return difference(a, b, 0, 4, "fig2, mu = 0 and 1", "P(z ≥ 8) at μ = 0 − at μ = 1");
}

Outcome shape_kept(const Data& d) {
  const Point a = point_of(select(d, fig2_scene(0, 0.88)), width_of_pz);
  const Point b = point_of(select(d, fig2_scene(1, 0.88)), width_of_pz);
  if (a.seeds() == 0 || b.seeds() == 0) return not_run("fig2, mu = 0 and 1");
  Outcome o;
  const double r = b.mean / a.mean;
  o.ours = "width of P(z): " + pm(a.mean, a.stderr_, 3) + " (μ = 0), " + pm(b.mean, b.stderr_, 3) + " (μ = 1); ratio " +
           pm(r, r * std::hypot(a.stderr_ / a.mean, b.stderr_ / b.mean), 3);
  std::vector<const Job*> all = a.jobs;
  all.insert(all.end(), b.jobs.begin(), b.jobs.end());
  o.scale = scale_of(all);
  // Equal widths within 10 % (TOST), the ratio's error by propagation on the fewer seeds' dof.
  const Estimate e{r - 1, r * std::hypot(a.stderr_ / a.mean, b.stderr_ / b.mean),
                   std::min(a.seeds(), b.seeds()) - 1.0};
  o.statistic = "ratio − 1: " + equivalence_text(e, 0.1, 3);
  o.verdict = by_equivalence(e, 0.1);
  return o;
}

// --- figure 5 --------------------------------------------------------------

Outcome split_peak(const Data& d) {
  Outcome o;
  std::vector<const Job*> all;
  std::string found;
  std::vector<std::string> absent;
  bool every = true, any = false;
  for (double mu : {0.0, 0.1, 0.2, 0.5, 1.0, 10.0}) {
    const auto jobs = select(d, fig2_scene(mu, 0.88));
    if (jobs.empty()) {
      absent.push_back("μ = " + fmt_g(mu));
      continue;
    }
    any = true;
    all.insert(all.end(), jobs.begin(), jobs.end());
    const SplitPeak s = split_second_peak(jobs);
    every = every && s.both;
    char b[96];
    std::snprintf(b, sizeof b, "%sμ = %g: %s", found.empty() ? "" : "; ", mu,
                  s.both ? (std::string("at ") + fmt3(s.r1) + " and " + fmt3(s.r2)).c_str() : "not both");
    found += b;
  }
  if (!any) return not_run("fig2, eps = 0.88");
  o.ours = found;
  o.scale = scale_of(all);
  o.statistic = every ? "both sub-peaks at every μ" : "a sub-peak missing";
  o.verdict = by(every);
  mark_parts_not_run(o, absent);
  return o;
}

Outcome peaks_weaken(const Data& d) {
  const Point a = point_of(select(d, fig2_scene(0, 0.88)), g_at_root3_peak);
  const Point b = point_of(select(d, fig2_scene(10, 0.88)), g_at_root3_peak);
  return difference(a, b, 0, 3, "fig2, mu = 0 and 10", "g(√3 d) at μ = 0 − at μ = 10");
}


// --- figure 8 --------------------------------------------------------------

Outcome few_sliding(const Data& d) {
  Outcome o;
  std::vector<const Job*> all;
  double worst = -1;
  std::string text;
  std::vector<std::string> absent;
  for (double mu : {0.1, 0.2, 0.5, 1.0, 10.0}) {
    const auto jobs = select(d, fig2_scene(mu, 0.88));
    if (jobs.empty()) {
      absent.push_back("μ = " + fmt_g(mu));
      continue;
    }
    all.insert(all.end(), jobs.begin(), jobs.end());
    const Point p = point_of(jobs, [](const Job& j) { return 100 * j.sliding_fraction; });
    text += (text.empty() ? "" : ", ") + pm(p.mean, p.stderr_, 2) + " % (μ = " + fmt_g(mu) + ")";
    const SeedSample s = seed_sample(p.values);
    worst = std::max(worst, t_interval({s.mean, s.se, s.dof()}, 0.95).hi);
  }
  if (all.empty()) return not_run("fig2, mu > 0");
  o.ours = text;
  o.scale = scale_of(all);
  o.statistic = "largest upper end of a 95 % t-interval: " + fmt3(worst) + " %";
  o.verdict = std::isfinite(worst) ? by(worst < 1.0) : Verdict::open;
  mark_parts_not_run(o, absent);
  return o;
}

// Rule d: a bin's error is the larger of its counting error over the pooled
// contacts and its seed scatter; "independent of μ" is every bin equal within
// ±kHistogramTolerance of the bulk contacts (TOST on the fewer seeds' dof).

Outcome force_ratio_collapse(const Data& d) {
  const auto a = select(d, fig2_scene(1, 0.88)), b = select(d, fig2_scene(10, 0.88));
  if (a.empty() || b.empty()) return not_run("fig2, mu = 1 and 10");
  Outcome o = histograms_equal(a, b, "ft_over_fn", "F_t/F_n", "at μ = 1 and 10", kHistogramTolerance);
  if (o.verdict != Verdict::open || !o.statistic.empty())
    o.note += "; above F_t/F_n = 1 the μ = 1 cone allows no contact while μ = 10 has a tail";
  return o;
}


Outcome no_sudden_drop(const Data& d) {
  const Point a = z_at(d, fig2_scene(0.001, 0.88)), b = z_at(d, fig2_scene(0, 0.88));
  return difference(a, b, kSaturationTolerance[0], 3, "rev2_fig2, mu = 0.001", "z(μ = 0.001) − z(μ = 0)");
}

// "… accompanied by a similar decrease in the final volume fraction": φᶠ at
// μ = 0 above φᶠ at μ = 1, paired by seed.
Outcome phi_falls(const Data& d) {
  const Point a = phi_at(d, fig2_scene(0, 0.88)), b = phi_at(d, fig2_scene(1, 0.88));
  return difference(a, b, 0, 4, "fig2, mu = 0 and 1", "φᶠ(μ = 0) − φᶠ(μ = 1)");
}


Outcome random_close_packing(const Data& d) {
  const auto jobs = select(d, fig2_scene(0, 0.88));
  if (jobs.empty()) return not_run("fig2, mu = 0");
  const SplitPeak peaks = split_second_peak(jobs);
  Outcome o = agree(point_of(jobs, phi_final), 0.64, 0.02, 4, "fig2, mu = 0");
  const bool placed = peaks.both && std::abs(peaks.r1 - std::sqrt(3.0)) <= 0.02 && std::abs(peaks.r2 - 2.0) <= 0.02;
  o.ours = "sub-peaks at " + (peaks.both ? fmt3(peaks.r1) + " d and " + fmt3(peaks.r2) + " d" : std::string("— (not both)")) +
           "; φᶠ = " + o.ours;
  if (o.verdict == Verdict::open) return o;
  o.statistic = std::string("sub-peaks within ±0.02 d of √3 d and 2 d: ") + (placed ? "yes" : "no") + "; φᶠ " +
                o.statistic + " (against 0.64 ± 0.02)";
  o.verdict = by(placed && o.verdict == Verdict::reproduced);
  o.note = "a proxy: our g(r) is not compared with a tabulated RCP g(r) (none is in the repository)";
  return o;
}

// "Frictionless hard-spheres appear to form isostatic packings regardless of
// construction history and restitution coefficient": z_∞ = 6 is fig7a-isostatic
// at ε = 0.88 and from rest; the proxy carries it to the other preparations
// run at μ = 0: z at ε = 0.26 and z poured with 100 mgd per grain each equal to
// z at ε = 0.88 from rest within ±0.02 (TOST, paired by seed; rule g).

Outcome lower_eps_lower_z(const Data& d) {
  EveryPart every;
  for (double mu : {0.1, 0.2, 0.5, 1.0, 10.0}) {
    const Point a = z_at(d, fig2_scene(mu, 0.88)), b = z_at(d, fig2_scene(mu, 0.26));
    if (a.seeds() == 0 || b.seeds() == 0) {
      every.add_absent("μ = " + fmt_g(mu));
      continue;
    }
    std::vector<const Job*> both = a.jobs;
    both.insert(both.end(), b.jobs.begin(), b.jobs.end());
    every.add("μ = " + fmt_g(mu), difference(a, b, 0, 3, "", "μ = " + fmt_g(mu)), both);
  }
  return every.outcome("fig2, both eps", "z(ε = 0.88) − z(ε = 0.26): ");
}

// "The exponent identity does not hold for frictional spheres": in every
// frictional set of figure 7b (rule g), α_f + α − 1 (α_f from the set's fit,
// α from g near contact at its stiffest k_n) outside ±0.03, the paper's error
// of α: its 95 % interval wholly outside (TOST's "different").

Outcome figure1_phi(const Data& d) {
  Outcome o = agree(phi_at(d, fig2_scene(0.5, 0.88)), 0.60, 0.005, 4, "fig2, mu = 0.5");
  o.note += std::string(o.note.empty() ? "" : "; ") +
            "the caption's 0.60 and the text's 0.61 (fig3-phi-frictional) cannot both hold within their digits";
  return o;
}

// Flow arrest against pouring: φ below, and P(ζ) alike ("a similar
// distribution of ζ was observed for a static packing created from flow
// arrest"): every bin within ±0.01 of the bulk contacts (TOST, rule d), twice
// figure 8's tolerance for "similar" against "independent of μ".

}  // namespace granstudy::report::judging
