// The hard-sphere limit: figure 6 (near-contact g and its exponent) and figure 7 (z against k_n, fitted).
#include "figures/plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "figures/fit.hpp"

namespace granstudy::figures {

bool fig6(Context& cx) {
  const Table t = query_to_csv(cx, "fig6");
  if (t.rows() == 0) return false;
  // One series per (mu, k_n); fit g = A h^-alpha over 1e-4 <= h <= 1e-2, where
  // the paper's power law holds (above 1e-2 the first shell's shape takes over).
  std::map<std::pair<double, double>, Series> by;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto key = std::make_pair(t.at(r, "mu"), t.at(r, "kn"));
    auto& s = by[key];
    s.title = "{/Symbol m} = " + fmt(key.first, "%g") + ", k_n = " + kn_label(key.second);
    s.pts.push_back({t.at(r, "h"), t.at(r, "g"), t.at(r, "g_stderr")});
  }
  // The legend's alpha is the report's statistic (report/claims.cpp): a fit
  // per seed over 1e-4 <= h <= 1e-2, then the mean and standard error over seeds.
  const Table per_seed = run_query(cx.db, query_text("fig6_per_seed"), cx.study, cx.second_study);
  std::map<std::pair<double, double>, std::map<double, std::vector<std::array<double, 2>>>> seed_bins;
  for (std::size_t r = 0; r < per_seed.rows(); ++r)
    seed_bins[{per_seed.at(r, "mu"), per_seed.at(r, "kn")}][per_seed.at(r, "seed")].push_back(
        {per_seed.at(r, "h"), per_seed.at(r, "g")});
  const auto seed_alpha = [&](const std::pair<double, double>& key) {
    std::vector<double> alphas;
    for (const auto& [seed, bins] : seed_bins[key]) {
      std::vector<double> x, y;
      for (const auto& [h, g] : bins)
        if (h >= 1e-4 && h <= 1e-2 && g > 0) x.push_back(h), y.push_back(g);
      if (x.size() >= 3) alphas.push_back(fit_power_law(x, y).value[0]);
    }
    double mean = 0, sq = 0;
    for (double a : alphas) mean += a / static_cast<double>(alphas.size());
    for (double a : alphas) sq += (a - mean) * (a - mean);
    const double n = static_cast<double>(alphas.size());
    const std::string error = alphas.size() > 1 ? " ± " + fmt(std::sqrt(sq / (n - 1) / n), "%.1g") : " (one seed)";
    return alphas.empty() ? std::string(": no fit") : ": {/Symbol a} = " + fmt(mean, "%.2f") + error + " (" +
                                                          std::to_string(alphas.size()) + " seeds)";
  };
  // Each series is fitted over two windows: the plotted one, and 1e-3..1e-1,
  // which shows how far the power law reaches (docs/reproduction.md "Figure 6").
  constexpr std::array<std::array<double, 2>, 2> windows{{{1e-4, 1e-2}, {1e-3, 1e-1}}};
  std::vector<Series> curves;
  nlohmann::json fits = nlohmann::json::array();
  for (auto& [key, s] : by) {
    for (std::size_t w = 0; w < windows.size(); ++w) {
      const auto [lo, hi] = windows[w];
      std::vector<double> x, y;
      for (const auto& p : s.pts)
        if (p[0] >= lo && p[0] <= hi && p[1] > 0) {
          x.push_back(p[0]);
          y.push_back(p[1]);
        }
      if (x.size() < 3) continue;
      const Fit f = fit_power_law(x, y);
      if (w == 0) s.title += seed_alpha(key);
      fits.push_back({{"mu", key.first}, {"kn", key.second}, {"h_lo", lo}, {"h_hi", hi}, {"alpha", f.value[0]},
                      {"alpha_err", f.error[0]}, {"points", x.size()}});
      std::fprintf(cx.opt.out, "fig6: mu = %g, k_n = %.0e, %g <= h <= %g: %s\n", key.first, key.second, lo, hi,
                   describe(f, {"alpha", "A"}).c_str());
    }
    curves.push_back(s);
  }
  cx.fits["fig6"] = fits;
  write_dat(cx.dir / "fig6.dat", curves);
  std::ostringstream b;
  b << "set logscale xy\nset xlabel '(r - d) / d'\nset ylabel 'g'\nset xrange [1e-5:0.1]\nset grid\nset key outside right top font ',9'\nset bars small\n"
    // (Two lines: in one, the title ran off the canvas's left edge.)
    << "set format x '10^{%L}'\nset title \"g near contact (seed means), " << pile_caption(per_seed)
    << ", {/Symbol e} = 0.88\\n{/Symbol a} fitted per seed over 10^{-4} ≤ h ≤ "
       "10^{-2}, mean ± SE over seeds; paper: {/Symbol a} = 0.52 ± 0.03\"\n"
    << "plot ";
  // Frictionless dashed with hollow circles, frictional solid with filled
  // ones; one colour per k_n (Okabe-Ito, told apart by hue), the same in both.
  std::vector<double> kns;
  for (const auto& [key, s] : by)
    if (std::find(kns.begin(), kns.end(), key.second) == kns.end()) kns.push_back(key.second);
  std::sort(kns.begin(), kns.end());
  const char* shades[] = {"#e69f00", "#56b4e9", "#009e73", "#d55e00", "#0072b2", "#cc79a7", "#000000"};
  std::size_t index = 0;
  for (const auto& [key, s] : by) {
    const auto k = static_cast<std::size_t>(std::find(kns.begin(), kns.end(), key.second) - kns.begin());
    const bool frictionless = key.first == 0.0;
    b << (index ? ", \\\n     " : "") << "'fig6.dat' index " << index << " using 1:2:3 with yerrorlines lw 1.5 dt "
      << (frictionless ? "2" : "1") << " pt " << (frictionless ? "6" : "7") << " ps 0.7 lc rgb '"
      << shades[std::min<std::size_t>(k, 6)] << "' title " << quote(s.title);
    ++index;
  }
  b << ", \\\n     0.3*x**(-0.5) with lines dt 4 lw 2 lc 'black' title 'slope -1/2'";
  write_and_plot(cx.opt, "fig6", b.str(), "1250,650");
  return true;
}

namespace {

struct Approach {
  Fit fit;
  ExponentInterval interval;
  nlohmann::json json;
};

// z = z_inf + a k^-alpha: the fit, the exponent's profile interval with the
// errors as given (not rescaled by chi2/dof, unlike the fit's errors:
// fit.hpp), and for a frictionless series the paper's curve against it.
Approach fit_approach(const std::vector<double>& k, const std::vector<double>& z, const std::vector<double>& sigma,
                      bool frictionless) {
  // (An error that is 0 or not finite weighs 1, fit.cpp: a pooled error of
  // 0, no seed scatter known, is equal weights.)
  const std::vector<double>& w = sigma;
  Approach r;
  r.fit = fit_hard_sphere_approach(k, z, w);
  r.interval = hard_sphere_exponent_interval(k, z, w);
  const Fit& f = r.fit;
  const ExponentInterval& pi = r.interval;
  double z_lo = 0, z_hi = 0;
  hard_sphere_profile_chi2(k, z, w, pi.lo, &z_lo);
  hard_sphere_profile_chi2(k, z, w, pi.hi, &z_hi);
  r.json = {{"z_inf", f.value[0]}, {"z_inf_err", f.error[0]}, {"a", f.value[1]}, {"alpha", f.value[2]},
            {"alpha_err", f.error[2]}, {"chi2", f.chi2}, {"dof", f.dof}};
  r.json["alpha_profile"] = {{"delta_chi2", 1.0}, {"best", pi.best}, {"lo", pi.lo}, {"hi", pi.hi},
                             {"bounded_lo", pi.bounded_lo}, {"bounded_hi", pi.bounded_hi},
                             {"chi2_min", pi.chi2_min}, {"z_inf_at_lo", z_lo}, {"z_inf_at_hi", z_hi}};
  if (frictionless)  // the paper's curve (z_inf = 6.01, alpha_n = 0.498, a at its best) against these points
    r.json["paper_curve_delta_chi2"] = hard_sphere_chi2(k, z, w, 6.01, 0.498) - pi.chi2_min;
  // The limit if the paper's exponent holds: alpha_n = 0.498 frictionless; for
  // friction the size of the exponent the paper prints (alpha_f ~ -1/4, "a
  // slower approach", docs/model.md figure 7). delta_chi2 says how much
  // worse than the best exponent it fits.
  const FixedExponentFit at = fit_hard_sphere_fixed_exponent(k, z, w, frictionless ? 0.498 : 0.25);
  r.json["at_paper_exponent"] = {{"alpha", at.alpha},   {"z_inf", at.z_inf}, {"z_inf_err", at.z_inf_err},
                                 {"a", at.a},           {"chi2", at.chi2},   {"delta_chi2", at.chi2 - pi.chi2_min}};
  return r;
}

}  // namespace

bool fig7(Context& cx) {
  const Table t = query_to_csv(cx, "fig7");
  if (t.rows() == 0) return false;
  std::map<std::pair<double, double>, Series> by;
  std::map<std::pair<double, double>, std::vector<double>> seeds_of;  // per point, as by's
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto key = std::make_pair(t.at(r, "mu"), t.at(r, "eps"));
    auto& s = by[key];
    s.title = "[{/Symbol m}, {/Symbol e}] = [" + fmt(key.first, "%g") + ", " + fmt(key.second, "%g") + "]";
    s.pts.push_back({t.at(r, "kn"), t.at(r, "z"), t.at(r, "z_stderr")});
    seeds_of[key].push_back(t.at(r, "seeds"));
  }
  // The paper's two panels: (a) frictionless, also as z - z_inf on log axes;
  // (b) the frictional sets, one colour and the caption's symbol each
  // (circles, triangles, squares, diamonds).
  std::vector<Series> panel_a, panel_b, panel_log;
  std::string lines_a, lines_b, lines_log;
  nlohmann::json fits = nlohmann::json::array();
  // The caption's sets and symbols; another set gets the next colour and a hollow circle.
  const std::vector<std::pair<double, double>> caption = {{0.5, 0.88}, {0.5, 0.5}, {0.5, 0.26}, {10.0, 0.26}};
  const char* symbols[] = {"7", "9", "5", "13", "6"};
  int others = 0;
  for (auto& [key, s] : by) {
    // A set of one k_n is no approach to the hard-sphere limit: a study that
    // also holds figure 2's mu (rev2_fig2, drawn beside for its k_n = 2e5
    // seeds) gives its points to the sets of figure 7, not sets of its own.
    if (s.pts.size() < 2) continue;
    const bool frictionless = key.first == 0.0;
    const auto in_caption = std::find(caption.begin(), caption.end(), key);
    const int set = in_caption != caption.end() ? static_cast<int>(in_caption - caption.begin()) : 4 + others++;
    // Okabe-Ito colours (told apart by colour-blind readers too), one per set.
    const char* colours[] = {"'#0072B2'", "'#D55E00'", "'#009E73'", "'#CC79A7'", "'#E69F00'"};
    const std::string colour = frictionless ? "rgb '#0072B2'" : std::string("rgb ") + colours[std::min(set, 4)];
    std::vector<double> k, z, e;
    const std::vector<double>& seeds = seeds_of[key];
    for (const auto& p : s.pts) {
      k.push_back(p[0]);
      z.push_back(p[1]);
      e.push_back(p[2]);
    }
    std::string curve, after;  // this series' fit curve; the paper's curve after it
    if (k.size() >= 4) {
      // Weights: the seed scatter pooled over the series' k_n (each point's
      // own standard error comes from four to eight seeds and is itself
      // uncertain by 25-40 %: a point whose seeds happen to agree would
      // outweigh all others). The per-point weighting is kept beside it.
      const std::vector<double> pooled = pooled_seed_errors(e, seeds);
      const Approach fit = fit_approach(k, z, pooled, frictionless);
      nlohmann::json row = fit.json;
      row["mu"] = key.first;
      row["eps"] = key.second;
      row["points"] = k.size();
      row["weights"] = "pooled seed scatter";
      row["pooled_stderr"] = pooled;
      row["per_point_weights"] = fit_approach(k, z, e, frictionless).json;
      const Fit& f = fit.fit;
      const ExponentInterval& pi = fit.interval;
      // A fit whose exponent the data do not bound (the Δχ² = 1 interval
      // reaches the end of the search on either side) says nothing about
      // z_∞: it is not drawn as a curve, and the legend says so.
      const bool constrained = pi.bounded_lo && pi.bounded_hi;
      row["constrained"] = constrained;
      const std::string interval = std::string("Δχ^2 = 1: ") + (pi.bounded_lo ? "" : "≤ ") + fmt(pi.lo, "%.2f") +
                                   " … " + (pi.bounded_hi ? fmt(pi.hi, "%.2f") : "∞");
      if (constrained) {
        curve = ", \\\n     [" + fmt(k.front(), "%g") + ":2e9] " + fmt(f.value[0], "%.10g") + " + " +
                fmt(f.value[1], "%.10g") + "*x**(-" + fmt(f.value[2], "%.10g") + ") with lines dt 2 lw 1.5 lc " + colour + " notitle";
        s.title += ": z_∞ = " + fmt(f.value[0], "%.3f") + " ± " + fmt(f.error[0], "%.3f") + ", {/Symbol a} = " +
                   fmt(f.value[2], "%.3f") + " (" + interval + ")";
        if (frictionless) {
          // The log panel: z - z_inf with our power law and the paper's slope through our softest point.
          Series lg;
          lg.title = "z - " + fmt(f.value[0], "%.3f") + " (ours)";
          for (const auto& p : s.pts) lg.pts.push_back({p[0], p[1] - f.value[0], p[2]});
          panel_log.push_back(lg);
          const double y0 = f.value[1] * std::pow(k.front(), -f.value[2]);
          lines_log += ", \\\n     [" + fmt(k.front(), "%g") + ":2e9] " + fmt(f.value[1], "%.10g") + "*x**(-" +
                       fmt(f.value[2], "%.10g") + ") with lines dt 2 lw 1.5 lc rgb '#0072B2' title 'our fit'" + ", \\\n     [" +
                       fmt(k.front(), "%g") + ":2e9] " + fmt(y0, "%.10g") + "*(x/" + fmt(k.front(), "%g") +
                       ")**(-0.498) with lines dt 4 lw 1.5 lc 'black' title \"the paper's slope −0.498\"";
          // The paper's curve, z_inf = 6.01, alpha = 0.498, its a fitted to our points.
          double a_paper = 0;
          hard_sphere_chi2(k, z, pooled, 6.01, 0.498, &a_paper);
          after += ", \\\n     [" + fmt(k.front(), "%g") + ":2e9] 6.01 + " + fmt(a_paper, "%.10g") +
                     "*x**(-0.498) with lines dt 4 lw 1.5 lc 'black' title \"the paper: z_∞ = 6.01, {/Symbol a} = "
                     "0.498 (ã fitted to ours)\"";
        }
      } else {
        s.title += ": fit unconstrained, not drawn ({/Symbol a}: " + interval + ")";
        if (!frictionless) s.title = s.title.substr(0, s.title.find(':')) + ": unconstrained fit, not drawn";
      }
      fits.push_back(row);
      std::string paper;
      if (row.contains("paper_curve_delta_chi2"))
        paper = ", the paper's z_inf = 6.01, alpha = 0.498: delta chi2 = " +
                fmt(row["paper_curve_delta_chi2"].get<double>(), "%.2f");
      const nlohmann::json& at = row["at_paper_exponent"];
      paper += "; at alpha = " + fmt(at["alpha"].get<double>(), "%g") + ": z_inf = " +
               fmt(at["z_inf"].get<double>(), "%.4f") + " +- " + fmt(at["z_inf_err"].get<double>(), "%.4f") +
               " (delta chi2 = " + fmt(at["delta_chi2"].get<double>(), "%.2f") + ")";
      std::fprintf(cx.opt.out,
                   "fig7: mu = %g, eps = %g (pooled errors %.4f .. %.4f): %s; alpha profile (delta chi2 = 1) %s%.3f .. %.3f%s%s\n",
                   key.first, key.second, *std::min_element(pooled.begin(), pooled.end()),
                   *std::max_element(pooled.begin(), pooled.end()), describe(f, {"z_inf", "a", "alpha"}).c_str(),
                   pi.bounded_lo ? "" : "<= ", pi.lo, pi.hi, pi.bounded_hi ? "" : " (not bounded above)", paper.c_str());
    }
    auto& panel = frictionless ? panel_a : panel_b;
    auto& lines = frictionless ? lines_a : lines_b;
    // (Built by appends: GCC 12 warns falsely on "literal" + std::string here.)
    std::string points = frictionless ? "'fig7a.dat' index " : "'fig7b.dat' index ";
    points += std::to_string(panel.size()) + " using 1:2:3 with yerrorbars lw 1.5 pt " +
              (frictionless ? "7" : symbols[std::min(set, 4)]) + " ps 1.1 lc " + colour + " title " + quote(s.title);
    lines += (lines.empty() ? "" : ", \\\n     ") + points + curve + after;
    panel.push_back(s);
  }
  cx.fits["fig7"] = fits;
  write_dat(cx.dir / "fig7a.dat", panel_a);
  write_dat(cx.dir / "fig7b.dat", panel_b);
  write_dat(cx.dir / "fig7a_log.dat", panel_log);
  std::ostringstream b;
  b << "set multiplot layout 1,3 title " << quote(pile_caption(t) + "; " + seeds_caption(t))
    << "\nset logscale x\nset xrange [1e5:1e10]\nset xlabel 'k_n (mg/d)'\nset grid\n"
    << "set key outside bottom center vertical Left reverse maxrows 8 font ',9'\nset format x '10^{%L}'\nset bars small\n"
    << "set title '(a) frictionless: z = z_∞ + a k_n^{-{/Symbol a}}'\nset ylabel 'z'\n";
  if (panel_a.empty()) b << "plot 6.0 with lines dt 2 lw 1.5 lc 'red' title 'isostatic z = 6 (no frictionless series)'\n";
  else b << "plot " << lines_a << ", \\\n     6.0 with lines dt 2 lw 1.5 lc 'red' title 'isostatic z = 6'\n";
  b << "set title '(a) on log axes: z - z_∞'\nset logscale y\nset ylabel 'z - z_∞'\nset format y '10^{%L}'\n";
  if (panel_log.empty()) b << "plot 1 with lines lc 'white' title 'no constrained frictionless fit'\n";
  else b << "plot 'fig7a_log.dat' index 0 using 1:2:3 with yerrorbars lw 1.5 pt 7 ps 1.1 lc rgb '#0072B2' title "
         << quote(panel_log[0].title) << lines_log << "\n";
  b << "unset logscale y\nset format y '%g'\nset title '(b) frictional: four [{/Symbol m}, {/Symbol e}] sets'\n"
    << "set ylabel 'z'\n"
    // z = 4 is the frictional limit from above: keep it off the frame, where it would not show.
    << "set yrange [3.9:*]\n";
  if (panel_b.empty()) b << "plot 4.0 with lines dt 2 lw 1.5 lc 'red' title 'z = 4 (no frictional series)'\n";
  else b << "plot " << lines_b << ", \\\n     4.0 with lines dt 2 lw 1.5 lc 'red' title 'z = 4'\n";
  b << "unset multiplot";
  write_and_plot(cx.opt, "fig7", b.str(), "1800,720");
  return true;
}

}  // namespace granstudy::figures
