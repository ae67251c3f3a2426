// The policy every judge uses (docs/reproduction.md "How a claim is judged"):
// numbers as the page prints them, a value against the paper's (rule a), differences
// paired or Welch's, equivalence (TOST, rule c), histograms bin by bin (rule d), a
// range at several points (rule g), the flow-arrest scene and its seeds. Each judge
// reads done jobs by their parameters (report/data.hpp `select`).
#include "report/judging.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace granstudy::report::judging {


// At least `digits` decimals, and enough that the error shows one significant figure.
std::string pm(double v, double e, int digits) {
  if (std::isfinite(e) && e > 0) digits = std::max(digits, std::min(8, -static_cast<int>(std::floor(std::log10(e)))));
  char b[96];
  if (std::isfinite(e)) std::snprintf(b, sizeof b, "%.*f ± %.*f", digits, std::abs(v), digits, e);
  else std::snprintf(b, sizeof b, "%.*f (one seed)", digits, std::abs(v));
  const std::string text = b, number = text.substr(0, text.find(' '));
  const bool negative = v < 0 && number.find_first_not_of("0.") != std::string::npos;  // never "−0.000"
  return (negative ? "−" : "") + text;
}

Outcome not_run(const std::string& what) {
  Outcome o;
  o.verdict = Verdict::not_run;
  o.note = "no done jobs: " + what;
  return o;
}

Verdict by(bool ok) { return ok ? Verdict::reproduced : Verdict::not_reproduced; }

// --- the policy (docs/reproduction.md "How a claim is judged") -------------

// A number with `digits` decimals and a real minus sign.
std::string num(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, std::abs(v));
  const bool negative = v < 0 && std::string(b).find_first_not_of("0.") != std::string::npos;
  return (negative ? "−" : "") + std::string(b);
}

std::string dof_text(double dof) {
  if (std::isinf(dof)) return "ν = ∞";
  char b[32];
  std::snprintf(b, sizeof b, "ν = %.3g", dof);
  return b;
}

std::string interval_text(const Interval& i, int digits) {
  std::string s = "[";  // (built by appends: GCC 12 warns falsely on "literal" + string here)
  s += num(i.lo, digits);
  s += ", ";
  s += num(i.hi, digits);
  s += "]";
  return s;
}

// Rule a, a value against the paper's: reproduced when the two-sided 95 %
// t-interval of ours − paper (the paper's error taken as exact) holds 0.
Outcome agree(const Point& p, double paper, double paper_err, int digits, const std::string& what) {
  if (p.seeds() == 0) return not_run(what);
  Outcome o;
  o.ours = pm(p.mean, p.stderr_, digits);
  o.scale = scale_of(p.jobs);
  if (p.seeds() < 2) {
    o.verdict = Verdict::open;
    o.note = "one seed: no error yet";
    return o;
  }
  const Estimate e = against_value(seed_sample(p.values), paper, paper_err);
  const SeedSample ours = seed_sample(p.values);
  o.estimate = Estimate{ours.mean, ours.se, ours.dof()};
  o.estimate_name = "ours";
  const Interval i = t_interval(e, 0.95);
  o.statistic = "ours − paper: 95 % t-interval " + interval_text(i, digits + 1) + " (" + dof_text(e.dof) + ")";
  o.verdict = by(i.lo <= 0 && 0 <= i.hi);
  return o;
}

// Two points that differ in one parameter but the seed are paired by seed
// (the same seed: the same start and bed, velocities from their own stream).
bool paired_by_seed(const Point& a, const Point& b) {
  if (a.jobs.size() != b.jobs.size() || a.jobs.empty()) return false;
  for (std::size_t k = 0; k < a.jobs.size(); ++k)
    if (a.jobs[k]->seed() != b.jobs[k]->seed()) return false;
  int keys = 0;
  for (auto it = a.jobs.front()->params.begin(); it != a.jobs.front()->params.end(); ++it)
    if (it.key() != "seed" && b.jobs.front()->params.value(it.key(), json()) != it.value()) ++keys;
  return keys == 1;
}

// a − b: paired where the protocol pairs them (rule a), else Welch's.
Estimate difference_of(const Point& a, const Point& b, bool& paired) {
  paired = paired_by_seed(a, b);
  return paired ? paired_difference(a.values, b.values) : welch_difference(seed_sample(a.values), seed_sample(b.values));
}

// Rule c: an equality judged by TOST against ±tolerance.
Verdict by_equivalence(const Estimate& e, double tolerance) {
  switch (equivalence_test(e, tolerance)) {
    case Equivalence::equivalent: return Verdict::reproduced;
    case Equivalence::different: return Verdict::not_reproduced;
    case Equivalence::undecided: return Verdict::open;
  }
  return Verdict::open;
}

std::string equivalence_text(const Estimate& e, double tolerance, int digits) {
  return "90 % t-interval " + interval_text(t_interval(e, 0.90), digits) + " against ±" + num(tolerance, digits) +
         " (95 %: " + interval_text(t_interval(e, 0.95), digits) + ", " + dof_text(e.dof) + ")";
}

// A difference of two points: equal within ±tolerance (TOST, `tolerance` > 0),
// or a − b above 0 (the 95 % interval's lower end above 0, `tolerance` = 0).
Outcome difference(const Point& a, const Point& b, double tolerance, int digits, const std::string& what,
                   const std::string& label) {
  if (a.seeds() == 0 || b.seeds() == 0) return not_run(what);
  Outcome o;
  bool paired = false;
  const Estimate e = difference_of(a, b, paired);
  o.ours = label + " = " + pm(e.value, e.se, digits);
  if (a.seeds() >= 2 && b.seeds() >= 2) {
    o.estimate = e;
    o.estimate_name = label;
  }
  std::vector<const Job*> all = a.jobs;
  all.insert(all.end(), b.jobs.begin(), b.jobs.end());
  o.scale = scale_of(all);
  if (a.seeds() < 2 || b.seeds() < 2) {
    o.verdict = Verdict::open;
    o.note = "one seed at a point: no error yet";
    return o;
  }
  const std::string how = paired ? "paired by seed" : "Welch";
  if (tolerance > 0) {
    o.statistic = equivalence_text(e, tolerance, digits + 1) + ", " + how;
    o.verdict = by_equivalence(e, tolerance);
  } else {
    const Interval i = t_interval(e, 0.95);
    o.statistic = "95 % t-interval " + interval_text(i, digits + 1) + " (" + dof_text(e.dof) + ", " + how + ")";
    o.verdict = by(i.lo > 0);
  }
  return o;
}

// A fitted quantity (its error from the fit's covariance): normal, ν = ∞.
Estimate from_fit(double value, double err) { return {value, err, INFINITY}; }

json fig2_scene(double mu, double eps) { return scene({{"mu", mu}, {"eps", eps}, {"kn", 2e5}, {"ke_stop", 1e-8}}); }

Point z_at(const Data& d, const json& where) { return point_of(select(d, where), coordination_number); }
Point phi_at(const Data& d, const json& where) { return point_of(select(d, where), phi_final); }


// Every set of figure 7: the frictionless one (7a), then the frictional ones (7b).
const std::vector<std::pair<double, double>>& figure7_sets() {
  static const std::vector<std::pair<double, double>> sets = {{0.0, 0.88}, {0.5, 0.88}, {0.5, 0.5}, {0.5, 0.26}, {10.0, 0.26}};
  return sets;
}


// --- flow arrest -----------------------------------------------------------

// Revision 2's protocol (docs/model.md "Flow arrest", fixed before its seeds
// ran): a steady flow at 22°, inside the window θ_r < θ < θ_max of Silbert et
// al. (2001, 2003) for these grains, for 500 √(d/g), then arrested at 15°,
// below θ_r at every pile height. (Revision 1 flowed at 24°: there half the
// seeds accelerated, crystallised and never arrested at 15°.)
json arrested() {
  return scene({{"mu", 0.5}, {"eps", 0.88}, {"kn", 2e5}, {"ke_stop", 1e-8}, {"flow_tilt", 22.0}, {"flow_time", 500.0},
                {"tilt", 15.0}});
}

// The flow-arrest jobs that did not arrest, by seed.
std::vector<const Job*> not_arrested_by_seed(const Data& d) {
  auto flowing = select_not_arrested(d, arrested());
  std::sort(flowing.begin(), flowing.end(), [](const Job* a, const Job* b) { return a->seed() < b->seed(); });
  return flowing;
}

// How many of the planned seeds arrested: part of every arrest claim.
std::string arrest_count(const Data& d) {
  const auto stopped = select(d, arrested()), flowing = not_arrested_by_seed(d);
  if (flowing.empty()) return "";
  std::string seeds;
  for (const Job* j : flowing) seeds += (seeds.empty() ? "" : ", ") + std::to_string(j->seed());
  return std::to_string(stopped.size()) + " of " + std::to_string(stopped.size() + flowing.size()) +
         " planned seeds arrested; judged on those (" + (flowing.size() == 1 ? "seed " : "seeds ") + seeds +
         " did not: arrest-arrests)";
}

// A claim about the arrested packings is judged on the seeds that arrested;
// with fewer than planned it cannot be reproduced (open), only not reproduced.
Outcome with_arrest_count(const Data& d, Outcome o) {
  if (o.verdict == Verdict::not_run) return o;
  if (const std::string n = arrest_count(d); !n.empty()) {
    o.note += (o.note.empty() ? "" : "; ") + n;
    if (o.verdict == Verdict::reproduced) {
      o.verdict = Verdict::open;
      o.note += "; fewer arrested seeds than planned: no \"reproduced\" from them";
    }
  }
  return o;
}

// "Packings generated by cessation of flow down an inclined plane": every
// planned seed arrests into a static packing (KE per grain below ke_stop); a
// seed still flowing when its KE stopped falling at the arrest angle is
// did_not_arrest, and one is enough to fail the protocol.


// Two sets of piles' histograms of `kind` (fractions of each pile's bulk
// contacts) bin by bin (rule d): equal within ±tolerance in every bin (TOST on
// the fewer seeds' dof), each bin's error the larger of its counting error over
// the pooled contacts and its seed error. `label` names the two sets.
Outcome histograms_equal(const std::vector<const Job*>& a, const std::vector<const Job*>& b, const std::string& kind,
                         const std::string& x_name, const std::string& label, double tolerance) {
  const Histogram ha = mean_histogram(a, kind), hb = mean_histogram(b, kind);
  Outcome o;
  std::vector<const Job*> all = a;
  all.insert(all.end(), b.begin(), b.end());
  o.scale = scale_of(all);
  const std::size_t bins = std::min(ha.mean.size(), hb.mean.size());
  const double dof = std::min(ha.seeds, hb.seeds) - 1.0;
  const auto bin_estimate = [&](std::size_t i) {
    const auto err = [](const Histogram& h, std::size_t k) {
      return std::max(h.counting_err[k], std::isfinite(h.err[k]) ? h.err[k] : 0.0);
    };
    return Estimate{ha.mean[i] - hb.mean[i], std::hypot(err(ha, i), err(hb, i)), dof};
  };
  double gap = 0, peak = 0, chi2 = 0, chi2_cone = 0;
  int with_error = 0, below = 0, equivalent = 0, different = 0;
  std::string worst;
  double worst_hi = -1;
  for (std::size_t i = 0; i < bins; ++i) {
    gap = std::max(gap, std::abs(ha.mean[i] - hb.mean[i]));
    peak = std::max({peak, ha.mean[i], hb.mean[i]});
    const Estimate e = bin_estimate(i);
    if (!(e.se > 0)) {  // no contact in the bin in either set: the same
      ++equivalent;
      continue;
    }
    chi2 += e.value * e.value / (e.se * e.se);
    ++with_error;
    if (ha.x[i] < 1.0) chi2_cone += e.value * e.value / (e.se * e.se), ++below;
    const Equivalence q = equivalence_test(e, tolerance);
    equivalent += q == Equivalence::equivalent;
    different += q == Equivalence::different;
    const Interval i90 = t_interval(e, 0.90);
    const double reach = std::max(std::abs(i90.lo), std::abs(i90.hi));
    if (reach > worst_hi) {
      worst_hi = reach;
      worst = "the widest bin, " + x_name + " ≈ " + fmt3(ha.x[i]) + ": " + equivalence_text(e, tolerance, 4);
    }
  }
  o.ours = "P(" + x_name + ") " + label + ", " + std::to_string(bins) + " bins; largest difference " + fmt3(gap) +
           " of contacts in a bin (the peak: " + fmt3(peak) + ")";
  if (dof < 1) {
    o.verdict = Verdict::open;
    o.note = "one seed: no seed error yet";
    return o;
  }
  o.statistic = std::to_string(equivalent) + " of " + std::to_string(bins) + " bins equal within ±" +
                num(tolerance, 3) + ", " + std::to_string(different) + " different; " + worst;
  o.verdict = different > 0 ? Verdict::not_reproduced
              : equivalent == static_cast<int>(bins) ? Verdict::reproduced
                                                     : Verdict::open;
  o.note = "each bin's error is the larger of its counting error over the contacts of all seeds and its seed "
           "error (rule d)";
  if (with_error > 0)
    o.sensitivity.push_back("χ² of the difference with these errors: " + fmt3(chi2) + " on " +
                            std::to_string(with_error) + " dof, p = " + fmt_p(chi2_survival(chi2, with_error)) +
                            (below > 0 && below < with_error
                                 ? "; bins below " + x_name + " = 1 only: χ² = " + fmt3(chi2_cone) + " on " +
                                       std::to_string(below) + " dof, p = " + fmt_p(chi2_survival(chi2_cone, below))
                                 : std::string()));
  return o;
}


// --- claims of the text: the method, §III C and the conclusions ------------

// A value the paper states as a range ("3–8·10⁶ δt") at each of several
// points: a point's 95 % t-interval inside the range's reach (touching it)
// counts as agreeing, one wholly outside as not; every point agreeing is
// reproduced, any not is not reproduced (rule g).
Outcome within_range(const std::vector<std::pair<std::string, Point>>& points, double lo, double hi, int digits,
                     const std::string& unit, const std::string& what) {
  Outcome o;
  std::vector<const Job*> all;
  std::string text, outside;
  std::vector<std::string> absent;
  bool one_seed = false;
  for (const auto& [name, p] : points) {
    if (p.seeds() == 0) {
      absent.push_back(name);
      continue;
    }
    all.insert(all.end(), p.jobs.begin(), p.jobs.end());
    text += std::string(text.empty() ? "(" : ", (") + pm(p.mean, p.stderr_, digits) + ")" + unit + " (" + name + ")";
    if (p.seeds() < 2) {
      one_seed = true;
      continue;
    }
    const SeedSample s = seed_sample(p.values);
    const Interval i = t_interval({s.mean, s.se, s.dof()}, 0.95);
    if (i.hi < lo || i.lo > hi) outside += (outside.empty() ? "" : ", ") + name + " " + interval_text(i, digits);
  }
  if (all.empty()) return not_run(what);
  o.ours = text;
  o.scale = scale_of(all);
  o.statistic = outside.empty() ? "every point's 95 % t-interval reaches the range"
                                : "95 % t-intervals wholly outside the range: " + outside;
  o.verdict = !outside.empty() ? Verdict::not_reproduced : one_seed ? Verdict::open : Verdict::reproduced;
  if (one_seed && outside.empty()) o.note = "one seed at a point: no error yet";
  mark_parts_not_run(o, absent);
  return o;
}

// "For k_n = 2·10⁵ mg/d, δt ≈ 10⁻⁴ √(d/g)": the time step of fig 2's jobs,
// which is a number of the protocol, not of a seed: inside what the one digit
// of "10⁻⁴" resolves, [0.95, 1.5)·10⁻⁴.

void EveryPart::add(const std::string& name, const Outcome& part, const std::vector<const Job*>& part_jobs,
                    const std::string& ours_text) {
  any = true;
  for (const Job* j : part_jobs)  // (a point shared by two parts counted once)
    if (std::find(jobs.begin(), jobs.end(), j) == jobs.end()) jobs.push_back(j);
  ours += (ours.empty() ? "" : "; ") + (ours_text.empty() ? part.ours : ours_text);
  tests += (tests.empty() ? "" : "; ") + name + ": " + (part.statistic.empty() ? part.note : part.statistic) + " → " +
           to_string(part.verdict);
  open = open || part.verdict == Verdict::open;
  different = different || part.verdict == Verdict::not_reproduced;
}

Outcome EveryPart::outcome(const std::string& what, const std::string& ours_head) const {
  if (!any) return not_run(what);
  Outcome o;
  o.ours = ours_head + ours;
  o.scale = scale_of(jobs);
  o.statistic = tests;
  o.verdict = different ? Verdict::not_reproduced : open ? Verdict::open : Verdict::reproduced;
  mark_parts_not_run(o, absent);
  return o;
}

void mark_parts_not_run(Outcome& o, const std::vector<std::string>& absent) {
  if (absent.empty()) return;
  o.parts_missing = true;
  if (o.verdict == Verdict::reproduced) o.verdict = Verdict::open;
  std::string s = "not run yet at this scale: ";
  for (std::size_t i = 0; i < absent.size(); ++i) s += (i ? ", " : "") + absent[i];
  o.note += (o.note.empty() ? "" : "; ") + s;
}
}  // namespace granstudy::report::judging
