#include "report/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "report/analysis.hpp"
#include "report/judging.hpp"
#include "report/svg.hpp"

namespace granstudy::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The scene of studies/rev2_accuracy.json with one knob set (the others at
// their defaults: dt_factor 0.05, skin 0.1, a KE check every 1000 steps).
Where setting_scene(const std::string& knob, double value) {
  Where w = scene({{"mu", 0.5}, {"eps", 0.88}, {"kn", 2e5}, {"ke_stop", 1e-8}, {"skin", 0.1}, {"ke_check_every", 1000}});
  w[knob] = knob == "ke_check_every" ? Where(static_cast<std::int64_t>(value)) : Where(value);
  return w;
}

// The planned seeds of one setting, by seed (empty where one is short).
std::map<int, const Job*> seeds_of(const Data& planned, const std::string& knob, double value) {
  std::map<int, const Job*> out;
  try {
    for (const Job* j : select(planned, setting_scene(knob, value))) out[j->seed()] = j;
  } catch (const IncompletePointSelected&) {
    out.clear();
  } catch (const UnreadableJobSelected&) {
    out.clear();  // (a job whose results cannot be read: the header names it; the setting is not judged)
  }
  return out;
}

// Every done seed of one setting, the plan aside (for what is shown so far).
std::map<int, const Job*> done_seeds_of(const Data& all, const std::string& knob, double value) {
  std::map<int, const Job*> out;
  for (const Job* j : select_readable(all, setting_scene(knob, value))) out[j->seed()] = j;
  return out;
}

std::string interval90(const Estimate& e, int digits) { return judging::interval_text(t_interval(e, 0.90), digits); }

const char* said(Equivalence q) {
  switch (q) {
    case Equivalence::equivalent: return "equal";
    case Equivalence::different: return "different";
    case Equivalence::undecided: return "undecided";
  }
  return "?";
}

}  // namespace

AccuracyStudy speed_against_error(const Data& d) {
  AccuracyStudy a;
  const Data planned = with_planned_seeds(d, a.planned);
  const auto finest = seeds_of(planned, "dt_factor", 0.01);
  a.finest_seeds = static_cast<int>(finest.size());
  for (const auto& [s, j] : finest) {
    a.finest_wall_s += j->wall_s / static_cast<double>(finest.size());
    a.finest_steps += static_cast<double>(j->steps) / static_cast<double>(finest.size());
  }
  const auto finest_done = done_seeds_of(d, "dt_factor", 0.01);
  a.finest_done = static_cast<int>(finest_done.size());
  std::vector<const Job*> all;
  for (const auto& [s, j] : finest) all.push_back(j);
  const std::vector<std::pair<std::string, double>> knobs = {
      {"dt_factor", 0.02}, {"dt_factor", 0.05}, {"dt_factor", 0.1}, {"dt_factor", 0.2}, {"skin", 0.05},
      {"skin", 0.2},       {"skin", 0.3},       {"ke_check_every", 250}, {"ke_check_every", 4000}};
  for (const auto& [knob, value] : knobs) {
    AccuracySetting s;
    s.knob = knob;
    s.value = value;
    s.label = knob + " " + fmt_g(value);
    const auto jobs = seeds_of(planned, knob, value);
    s.seeds = static_cast<int>(jobs.size());
    const auto done = done_seeds_of(d, knob, value);
    s.done = static_cast<int>(done.size());
    std::vector<double> z_done, zf_done, phi_done, phif_done;  // (the pairs so far)
    for (const auto& [seed, j] : done)
      if (const auto f = finest_done.find(seed); f != finest_done.end()) {
        z_done.push_back(j->coordination_number), phi_done.push_back(j->phi_final);
        zf_done.push_back(f->second->coordination_number), phif_done.push_back(f->second->phi_final);
      }
    s.pairs = static_cast<int>(z_done.size());
    if (s.pairs > 0)
      s.dz_so_far = paired_difference(z_done, zf_done), s.dphi_so_far = paired_difference(phi_done, phif_done);
    s.complete = s.seeds == a.planned && a.finest_seeds == a.planned;
    for (const auto& [seed, j] : jobs) {
      s.wall_s += j->wall_s / static_cast<double>(jobs.size());
      s.steps += static_cast<double>(j->steps) / static_cast<double>(jobs.size());
      all.push_back(j);
    }
    if (s.complete) {
      // Paired where both count the same seeds; a stalled seed replaced by the next on one side only
      // (rule b) leaves seeds without a pair: then Welch's difference, as the claims do (rule a).
      bool same_seeds = true;
      for (const auto& [seed, j] : jobs) same_seeds = same_seeds && finest.count(seed) == 1;
      std::vector<double> z, zf, p, pf;
      for (const auto& [seed, j] : jobs) z.push_back(j->coordination_number), p.push_back(j->phi_final);
      for (const auto& [seed, j] : finest) zf.push_back(j->coordination_number), pf.push_back(j->phi_final);
      s.paired = same_seeds;
      s.dz = same_seeds ? paired_difference(z, zf) : welch_difference(seed_sample(z), seed_sample(zf));
      s.dphi = same_seeds ? paired_difference(p, pf) : welch_difference(seed_sample(p), seed_sample(pf));
      s.z_equal = equivalence_test(s.dz, a.z_tolerance);
      s.phi_equal = equivalence_test(s.dphi, a.phi_tolerance);
    }
    a.settings.push_back(s);
  }
  a.scale = scale_of(all);
  return a;
}

std::string accuracy_section(const AccuracyStudy& a) {
  std::string o =
      "The time step (dt_factor, the fraction of the collision time), the Verlet skin and the KE-check cadence, "
      "each against the finest setting (dt_factor 0.01 at the default skin 0.1 and a check every 1000 steps) in "
      "fig2's scene at μ = 0.5, ε = 0.88 (`studies/rev2_accuracy.json`): z and φᶠ of each setting minus the "
      "finest's, paired by seed, " + std::to_string(a.planned) +
      " seeds a setting (from the measured scatter: docs/reproduction.md \"Speed against error\"), equal when the "
      "90 % t-interval lies inside ±" + fmt_g(a.z_tolerance) + " in z and ±" + fmt_g(a.phi_tolerance) +
      " in φᶠ (the saturation claims' tolerances), different when the 95 % interval lies outside. A job's cost is "
      "the mean over its seeds of its wall seconds (all attempts, one core each, as the queue ran them: beside "
      "other jobs on a shared machine, so ±30 % a job) and of its time steps, the cost free of the machine's load "
      "(a step at one time step costs what it costs at another, to the neighbour-list rebuilds).\n\n";
  if (a.finest_seeds < a.planned) {
    o += "Not judged yet: the finest setting has " + std::to_string(a.finest_done) + " of its " +
         std::to_string(a.planned) + " seeds done (`granstudy run studies/rev2_accuracy.json`).";
    bool any = false;
    for (const auto& s : a.settings) any = any || s.pairs > 0;
    if (!any) return o + "\n";
    o += " So far, each setting's done seeds paired with the finest's (shown, not judged: the plan's seeds are "
         "not all done):\n\n| setting | seeds done | pairs | z − z(finest) | φᶠ − φᶠ(finest) |\n"
         "| --- | --- | --- | --- | --- |\n";
    for (const auto& s : a.settings) {
      if (s.pairs == 0) continue;
      const auto shown = [&](const Estimate& e, int digits) {
        return judging::num(e.value, digits) + (s.pairs >= 2 ? " " + interval90(e, digits) : std::string(" (one pair)"));
      };
      o += "| " + s.label + " | " + std::to_string(s.done) + " | " + std::to_string(s.pairs) + " | " +
           shown(s.dz_so_far, 3) + " | " + shown(s.dphi_so_far, 4) + " |\n";
    }
    return o;
  }
  o += "| setting | seeds | z − z(finest) (90 % interval) | φᶠ − φᶠ(finest) (90 % interval) | z, φᶠ | wall s a job | "
       "10⁶ steps a job | faster than the finest (wall; steps) |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
  o += "| dt_factor 0.01 (the finest) | " + std::to_string(a.finest_seeds) + " | — | — | — | " +
       judging::num(a.finest_wall_s, 0) + " | " + judging::num(a.finest_steps / 1e6, 2) + " | 1× |\n";
  const AccuracySetting* coarsest = nullptr;
  for (const auto& s : a.settings) {
    const std::string gain = s.wall_s > 0 && s.steps > 0 ? judging::num(a.finest_wall_s / s.wall_s, 2) + "×; " +
                                                               judging::num(a.finest_steps / s.steps, 2) + "×"
                                                         : "—";
    const std::string cost =
        s.seeds == 0 ? "— | — | —" : judging::num(s.wall_s, 0) + " | " + judging::num(s.steps / 1e6, 2) + " | " + gain;
    if (!s.complete) {
      o += "| " + s.label + " | " + std::to_string(s.seeds) + " | short of its seeds | — | — | " + cost + " |\n";
      continue;
    }
    o += "| " + s.label + (s.paired ? "" : " (Welch: a stalled seed replaced)") + " | " + std::to_string(s.seeds) +
         " | " + judging::num(s.dz.value, 3) + " " + interval90(s.dz, 3) +
         " | " + judging::num(s.dphi.value, 4) + " " + interval90(s.dphi, 4) + " | " + said(s.z_equal) + ", " +
         said(s.phi_equal) + " | " + cost + " |\n";
    if (s.knob == "dt_factor" && s.z_equal == Equivalence::equivalent && s.phi_equal == Equivalence::equivalent &&
        (coarsest == nullptr || s.value > coarsest->value))
      coarsest = &s;
  }
  o += "\n";
  // (A time step still short of its seeds may yet be the coarsest equal one: then the verdict is so far.)
  int steps_judged = 0, steps_all = 0;
  for (const auto& s : a.settings)
    if (s.knob == "dt_factor") ++steps_all, steps_judged += s.complete ? 1 : 0;
  if (steps_judged < steps_all)
    o += "So far (" + std::to_string(steps_judged) + " of the " + std::to_string(steps_all) +
         " coarser time steps have their seeds): ";
  if (coarsest != nullptr) {
    o += "**The coarsest time step whose z and φᶠ equal the finest's: dt_factor " + fmt_g(coarsest->value) +
         "**: a job takes " + judging::num(a.finest_steps / coarsest->steps, 2) + " times fewer steps than at 0.01 (" +
         judging::num(a.finest_wall_s / coarsest->wall_s, 2) + " times less wall time, as the jobs ran).";
  } else {
    o += std::string(steps_judged < steps_all ? "**no coarser time step judged is shown equal to the finest in both z and φᶠ**"
                                              : "**No coarser time step is shown equal to the finest in both z and φᶠ**") +
         " (each is different or undecided).";
  }
  return o + " " + a.scale + ".\n";
}

namespace {

// One panel: each complete setting's difference of `what` (z or φᶠ) from the
// finest, its 90 % interval as the bar, against its wall time a job.
ReportFigure difference_figure(const AccuracyStudy& a, bool phi) {
  SvgPlot p;
  const std::string q = phi ? "φᶠ" : "z";
  const double tolerance = phi ? a.phi_tolerance : a.z_tolerance;
  p.title = "Speed against error: " + q + " − " + q + "(finest) against wall time a job";
  p.xlabel = "wall seconds a job (one core)";
  p.ylabel = q + " − " + q + "(dt_factor 0.01)";
  p.logx = true;
  std::map<std::string, SvgSeries> by_knob;
  int colour = 1;
  double lo = INFINITY, hi = 0;
  for (const auto& s : a.settings) {
    if (!s.complete || !(s.wall_s > 0)) continue;
    auto [it, fresh] = by_knob.try_emplace(s.knob);
    if (fresh) it->second = SvgSeries{s.knob + " (90 % interval, paired by seed)", {}, false, false, colour, colour - 1}, ++colour;
    const Estimate& e = phi ? s.dphi : s.dz;
    const Interval i = t_interval(e, 0.90);
    it->second.pts.push_back({s.wall_s, e.value, 0.5 * (i.hi - i.lo)});
    lo = std::min(lo, s.wall_s), hi = std::max(hi, s.wall_s);
  }
  for (auto& [k, s] : by_knob) p.series.push_back(s);
  lo = std::min(lo, a.finest_wall_s) / 1.5, hi = std::max(hi, a.finest_wall_s) * 1.5;
  p.xrange = std::array<double, 2>{lo, hi};
  p.series.push_back({"tolerance ±" + fmt_g(tolerance), {{lo, tolerance, kNaN}, {hi, tolerance, kNaN}}, true, true, 5, 0});
  p.series.push_back({"", {{lo, -tolerance, kNaN}, {hi, -tolerance, kNaN}}, true, true, 5, 0});
  return ReportFigure{phi ? "accuracy_phi" : "accuracy",
                      "Each setting's " + q + " minus the finest's (bars: the 90 % t-interval of the paired "
                      "difference) against its wall time a job, with the tolerance band. " + a.scale + ".",
                      render_svg(p)};
}

}  // namespace

std::vector<ReportFigure> accuracy_figures(const AccuracyStudy& a) {
  const bool any = std::any_of(a.settings.begin(), a.settings.end(),
                               [](const AccuracySetting& s) { return s.complete && s.wall_s > 0; });
  if (!any) return {};
  return {difference_figure(a, false), difference_figure(a, true)};
}

}  // namespace granstudy::report
