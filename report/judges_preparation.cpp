// The judges of figure 9, the flow arrest and the method: the starting density,
// the preparation (initial KE, Hertz), the time step and run lengths, and the
// construction history of frictionless packings.
#include "report/judging.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace granstudy::report::judging {

Outcome flow_arrests(const Data& d) {
  const auto stopped = select(d, arrested()), flowing = not_arrested_by_seed(d);
  if (stopped.empty() && flowing.empty()) return not_run("rev2_flow_arrest");
  Outcome o;
  std::vector<const Job*> all = stopped;
  all.insert(all.end(), flowing.begin(), flowing.end());
  o.scale = scale_of(all);
  o.ours = std::to_string(stopped.size()) + " of " + std::to_string(all.size()) + " seeds arrested";
  for (const Job* j : flowing) {
    char b[160];
    std::snprintf(b, sizeof b, "; seed %d did not: KE per grain %.3g mgd, z %.2f, %.0f %% of contacts sliding", j->seed(),
                  j->ke_per_grain, j->coordination_number, 100 * j->sliding_fraction);
    o.ours += b;
  }
  o.statistic = flowing.empty() ? "every seed arrested" : std::to_string(flowing.size()) + " did not arrest";
  o.verdict = by(flowing.empty());
  return o;
}


// --- figure 9 --------------------------------------------------------------

// Rule e: the paper states no error for its fit, so its curve is judged
// against our points within a band stated in advance: every point's seed
// mean equal to 0.5778 + 0.0567 exp(−4.3 φⁱ) within ±kFig9Band (TOST).
constexpr double kFig9Band = 0.003;  // 5 % of the curve's span B = 0.0567

Outcome fig9_fit(const Data& d) {
  const auto pts = points_by(select(d, fig9_scene()), "phi_i", phi_final);
  if (pts.size() < 4) return not_run("fig9_tall, four phi_i");
  Outcome o;
  std::vector<const Job*> all;
  std::string parts;
  int equivalent = 0, different = 0;
  for (const auto& [phi_i, p] : pts) {
    all.insert(all.end(), p.jobs.begin(), p.jobs.end());
    const double paper = 0.5778 + 0.0567 * std::exp(-4.3 * phi_i);
    const Estimate e = against_value(seed_sample(p.values), paper, 0.0);
    const Equivalence q = equivalence_test(e, kFig9Band);
    equivalent += q == Equivalence::equivalent;
    different += q == Equivalence::different;
    parts += (parts.empty() ? "" : "; ") + std::string("φⁱ = ") + fmt_g(phi_i) + ": " + num(e.value, 4) + ", 90 % " +
             interval_text(t_interval(e, 0.90), 4);
  }
  o.ours = "ours − the paper's curve: " + parts;
  o.scale = scale_of(all);
  o.statistic = std::to_string(equivalent) + " of " + std::to_string(pts.size()) + " points within ±" +
                num(kFig9Band, 3) + ", " + std::to_string(different) + " outside";
  o.verdict = different > 0 ? Verdict::not_reproduced
              : equivalent == static_cast<int>(pts.size()) ? Verdict::reproduced
                                                           : Verdict::open;
  // The fit itself, beside: our (A, B, C) against the paper's digits.
  if (const auto f = packing_against_phi_i(d, true)) {
    const double joint = report::joint_chi2({f->A, f->B, f->C}, f->cov, {0.5778, 0.0567, 4.3}, {5e-5, 5e-5, 0.05});
    o.sensitivity.push_back("our fit φᶠ = " + pm(f->A, f->A_err, 4) + " + " + pm(f->B, f->B_err, 4) + " exp(−(" +
                            pm(f->C, f->C_err, 1) + ") φⁱ) (pooled weights); its joint test against the paper's "
                            "digits: χ² = " + fmt3(joint) + ", p = " + fmt_p(chi2_survival(joint, 3)) +
                            " (near-singular: the parameters correlate at |r| ≈ 0.98)");
  }
  return o;
}

Outcome dilute_denser(const Data& d) {
  const auto pts = points_by(select(d, fig9_scene()), "phi_i", phi_final);
  if (pts.size() < 2) return not_run("fig9_tall");
  return difference(pts.begin()->second, pts.rbegin()->second, 0, 4, "fig9_tall",
                    "φᶠ(φⁱ = " + fmt_g(pts.begin()->first) + ") − φᶠ(φⁱ = " + fmt_g(pts.rbegin()->first) + ")");
}

Outcome extrapolated_not_isostatic(const Data& d) {
  const auto e = z_extrapolated_to_phi_f(d, false);
  if (!e) return not_run("fig9_tall, four phi_i with two seeds");
  Outcome o;
  o.ours = "z(φⁱ = φᶠ = " + fmt3(e->phi) + ") = " + pm(e->z, e->z_err, 3) + " (a line through z(φⁱ), " +
           std::to_string(e->points) + " points)";
  o.scale = e->scale;
  const Interval i = t_interval(from_fit(e->z - 4.0, e->z_err), 0.95);
  o.statistic = "z − 4: 95 % interval " + interval_text(i, 3) + " (the line's error)";
  o.verdict = by(i.lo > 0);
  o.note = "extrapolated from φⁱ ≤ " + fmt_g(e->phi_i_max) + "; the error is the line's alone (φᶠ's is smaller)";
  const auto dense = z_extrapolated_to_phi_f(d, true);
  if (dense) {
    const Interval di = t_interval(from_fit(dense->z - 4.0, dense->z_err), 0.95);
    o.sensitivity.push_back("a line through the densest half of the starts: " + pm(dense->z, dense->z_err, 3) +
                            ", z − 4: 95 % interval " + interval_text(di, 3) + ": " + to_string(by(di.lo > 0)));
  }
  return o;
}


// --- the preparation: initial KE and Hertz ---------------------------------

Outcome same_packing(const Data& d, const json& change, const std::string& what) {
  // "Identical within sample-to-sample fluctuations": each paired difference
  // (the same seed: the same start and bed) equal to 0 within twice the seed
  // standard deviation of the piles at rest (TOST), for z and φᶠ at μ = 0 and 0.5.
  Outcome o;
  std::vector<const Job*> all;
  std::string text, tests;
  bool any = false, open = false, different = false;
  std::vector<std::string> absent;
  for (double mu : {0.0, 0.5}) {
    json w = fig2_scene(mu, 0.88);
    for (const auto& [k, v] : change.items()) w[k] = v;
    const auto jobs = select(d, w), base = select(d, fig2_scene(mu, 0.88));
    if (jobs.empty() || base.empty()) {
      absent.push_back("μ = " + fmt_g(mu));
      continue;
    }
    any = true;
    all.insert(all.end(), jobs.begin(), jobs.end());
    for (bool phi : {false, true}) {
      const auto q = phi ? phi_final : coordination_number;
      const Point a = point_of(jobs, q), b = point_of(base, q);
      const int digits = phi ? 4 : 3;
      bool paired = false;
      const Estimate e = difference_of(a, b, paired);
      const double tolerance = 2 * seed_sample(b.values).sd;
      const std::string name = std::string(phi ? "Δφ" : "Δz") + "(μ = " + fmt_g(mu) + ")";
      text += (text.empty() ? "" : "; ") + name + " = " + pm(e.value, e.se, digits);
      const Verdict v = by_equivalence(e, tolerance);
      tests += (tests.empty() ? "" : "; ") + name + ": " + equivalence_text(e, tolerance, digits + 1) +
               (paired ? ", paired" : ", Welch") + " → " + to_string(v);
      open = open || v == Verdict::open;
      different = different || v == Verdict::not_reproduced;
    }
  }
  if (!any) return not_run(what);
  o.ours = text;
  o.scale = scale_of(all);
  o.statistic = tests;
  o.verdict = different ? Verdict::not_reproduced : open ? Verdict::open : Verdict::reproduced;
  mark_parts_not_run(o, absent);
  return o;
}

Outcome hertz_conclusion(const Data& d) {
  json w0 = fig2_scene(0, 0.88), w5 = fig2_scene(0.5, 0.88);
  // At the stall rule's default 100 sqrt(d/g) the Hertz piles' slow surfaces
  // stalled (studies/preparation.json): the study runs them at 300.
  for (json* w : {&w0, &w5}) {
    (*w)["contact"] = "hertz";
    (*w)["stall_time"] = 300.0;
  }
  const Point a = z_at(d, w0), b = z_at(d, w5);
  if (a.seeds() == 0 || b.seeds() == 0) return not_run("preparation, contact = hertz");
  Outcome o = difference(a, b, 0, 3, "preparation", "Hertz: z(μ = 0) − z(μ = 0.5)");
  o.ours += "; z(μ = 0.5) = " + pm(b.mean, b.stderr_, 3);
  if (b.seeds() >= 2) {
    const SeedSample s = seed_sample(b.values);
    const Interval i = t_interval({s.mean - 4.0, s.se, s.dof()}, 0.95);
    o.statistic += "; z(μ = 0.5) − 4: 95 % t-interval " + interval_text(i, 3);
    if (o.verdict == Verdict::reproduced && !(i.lo > 0)) o.verdict = Verdict::not_reproduced;
  }
  return o;
}

// "There is no sudden drop from z = 6 as friction is turned on; rather there
// is a gradual decrease": z at the smallest μ run (0.001) equal to z at μ = 0
// within what figure 2 resolves (kSaturationTolerance), paired by seed.

Outcome time_step(const Data& d) {
  const auto jobs = select(d, fig2_scene(0.5, 0.88));
  if (jobs.empty()) return not_run("fig2, mu = 0.5");
  double lo = jobs.front()->dt, hi = lo;
  for (const Job* j : jobs) lo = std::min(lo, j->dt), hi = std::max(hi, j->dt);
  Outcome o;
  char b[96];
  std::snprintf(b, sizeof b, "δt = %.4g √(d/g)", lo);
  o.ours = b;
  if (hi != lo) o.ours += " … " + fmt3(hi);
  o.scale = scale_of(jobs);
  o.statistic = "inside [0.95·10⁻⁴, 1.5·10⁻⁴): " + std::string(lo >= 0.95e-4 && hi < 1.5e-4 ? "yes" : "no");
  o.verdict = by(lo >= 0.95e-4 && hi < 1.5e-4);
  o.note = "δt = 0.05 √(m/k_n) by the protocol (docs/model.md \"Time step\"), the same at every seed";
  return o;
}

// "… run until the kinetic energy per particle was less than 10⁻⁸ mgd for
// small k_n … This requires 3–8·10⁶ δt for small k_n": the steps of every
// fig 2 point at ε = 0.88 (rule g).
Outcome run_length(const Data& d) {
  std::vector<std::pair<std::string, Point>> pts;
  for (double mu : {0.0, 0.1, 0.2, 0.5, 1.0, 10.0})
    pts.push_back({"μ = " + fmt_g(mu), point_of(select(d, fig2_scene(mu, 0.88)),
                                                [](const Job& j) { return j.steps / 1e6; })});
  Outcome o = within_range(pts, 3.0, 8.0, 2, "·10⁶", "fig2, eps = 0.88");
  if (o.verdict != Verdict::not_run)
    o.note += std::string(o.note.empty() ? "" : "; ") +
              "steps from the pour to KE per grain < 10⁻⁸ mgd (after the KE fell below half its peak, docs/model.md "
              "\"Stopping\"); the run length depends on the pile's width as well as its height: frictionless piles of "
              "20 d × 20 d took two to three times the steps of those of 10 d × 10 d (docs/reproduction.md \"The two "
              "scales\")";
  return o;
}

// "… and 4–8·10⁷ δt for k_n = 2·10⁹ mg/d": the steps of the k_n = 2·10⁹ jobs
// of every set of figure 7 (studies/fig7_full.json runs them).


Outcome run_length_stiff(const Data& d) {
  std::vector<std::pair<std::string, Point>> pts;
  for (const auto& [mu, eps] : figure7_sets()) {
    std::string name = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
    name += fmt_g(mu) + ", " + fmt_g(eps) + "]";
    pts.push_back({name, point_of(select(d, scene({{"mu", mu}, {"eps", eps}, {"kn", 2e9}})),
                                  [](const Job& j) { return j.steps / 1e7; })});
  }
  return within_range(pts, 4.0, 8.0, 2, "·10⁷", "k_n = 2e9 (studies/fig7_full.json)");
}

// "The stiffest spheres with k_n = 2·10⁹ mg/d in these packings experience
// strains δ/d ≲ 10⁻⁸": the mean overlap of each set of figure 7 at its
// stiffest k_n, taken to 2·10⁹ by Hooke's law at unchanged forces
// (δ = F/k_n, so δ(2·10⁹) = δ(k) k/2·10⁹); "≲" read as within half a decade:
// every set's 95 % upper end below √10·10⁻⁸ (rule g).

Outcome frictionless_any_history(const Data& d) {
  const Point base = z_at(d, fig2_scene(0, 0.88));
  json hot = fig2_scene(0, 0.88);
  hot["init_ke"] = 100.0;
  const std::vector<std::pair<std::string, Point>> others = {{"ε = 0.26", z_at(d, fig2_scene(0, 0.26))},
                                                             {"init KE 100 mgd", z_at(d, hot)}};
  EveryPart every;
  for (const auto& [name, p] : others) {
    if (p.seeds() == 0 || base.seeds() == 0) {
      every.add_absent(name);
      continue;
    }
    std::vector<const Job*> both = p.jobs;
    both.insert(both.end(), base.jobs.begin(), base.jobs.end());
    every.add(name, difference(p, base, kSaturationTolerance[0], 3, "", "z(" + name + ") − z(ε = 0.88, at rest)"), both);
  }
  Outcome o = every.outcome("fig2, preparation: mu = 0");
  if (o.verdict != Verdict::not_run)
    o.note += std::string(o.note.empty() ? "" : "; ") +
              "at k_n = 2·10⁵: the hard-sphere limit itself is fitted at ε = 0.88 from rest only (fig7a-isostatic)";
  return o;
}

// "It is far easier to drain residual kinetic energy from Hookean systems en
// route to a static packing" (footnote 7): the time to a static packing
// (steps × δt, √(d/g)) of Hertz piles minus Hooke piles at μ = 0 and 0.5,
// each 95 % t-interval (Welch: the protocols differ in more than one key)
// above 0 (rule g). Stalled piles are left out by rule b (replaced by the next
// seed); how many stalled is shown.

Outcome hertz_harder_to_drain(const Data& d) {
  EveryPart every;
  const auto settle_time = [](const Job& j) { return static_cast<double>(j.steps) * j.dt; };
  for (double mu : {0.0, 0.5}) {
    json hertz = fig2_scene(mu, 0.88);
    hertz["contact"] = "hertz";
    hertz["stall_time"] = 300.0;
    const Point a = point_of(select(d, hertz), settle_time), b = point_of(select(d, fig2_scene(mu, 0.88)), settle_time);
    if (a.seeds() == 0 || b.seeds() == 0) {
      every.add_absent("μ = " + fmt_g(mu));
      continue;
    }
    std::vector<const Job*> both = a.jobs;
    both.insert(both.end(), b.jobs.begin(), b.jobs.end());
    const Outcome one = difference(a, b, 0, 0, "", "t(Hertz) − t(Hooke) at μ = " + fmt_g(mu));
    every.add("μ = " + fmt_g(mu), one, both, one.ours + " √(d/g) (Hooke: " + pm(b.mean, b.stderr_, 0) + ")");
  }
  Outcome o = every.outcome("preparation, contact = hertz");
  if (o.verdict != Verdict::not_run)
    o.note += std::string(o.note.empty() ? "" : "; ") +
              "time to KE per grain < 10⁻⁸ mgd; the Hertz piles run with the stall rule at 300 √(d/g) "
              "(at 100 their slow surfaces stalled, studies/preparation.json)";
  return o;
}

// "For smaller values of ε … the spheres have less ability to move from the
// first position where they are mechanically stable": figure 2's ε = 0.26 curve
// below its ε = 0.88 curve at every μ > 0 run at both, z(0.88) − z(0.26) paired
// by seed, each 95 % t-interval above 0 (rule g).

constexpr double kSimilarHistogramTolerance = 0.01;

Outcome arrested_zeta_like_poured(const Data& d) {
  const auto a = select(d, arrested()), b = select(d, fig2_scene(0.5, 0.88));
  if (a.empty() || b.empty()) return not_run("rev2_flow_arrest");
  return with_arrest_count(
      d, histograms_equal(a, b, "zeta", "ζ", "arrested and poured (μ = 0.5)", kSimilarHistogramTolerance));
}


}  // namespace granstudy::report::judging
