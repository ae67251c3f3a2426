#include "report/plots.hpp"

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "report/analysis.hpp"
#include "report/svg.hpp"

namespace granstudy::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::array<double, 3>> curve(double lo, double hi, bool log, const std::function<double(double)>& f) {
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i <= 120; ++i) {
    const double t = i / 120.0;
    const double x = log ? lo * std::pow(hi / lo, t) : lo + (hi - lo) * t;
    pts.push_back({x, f(x), kNaN});
  }
  return pts;
}

std::optional<ReportFigure> friction_sweep(const Data& d) {
  const std::vector<double> mus = {0, 0.001, 0.01, 0.03, 0.1, 0.2, 0.5, 1, 10};
  SvgPlot p;
  p.title = "Figure 2: z against μ (k_n = 2·10⁵)";
  p.xlabel = "μ (positions, not to scale)";
  p.ylabel = "z (bulk)";
  for (std::size_t i = 0; i < mus.size(); ++i) p.xticks.emplace_back(static_cast<double>(i), fmt_g(mus[i]));
  p.xrange = std::array<double, 2>{-0.4, static_cast<double>(mus.size()) - 0.6};
  // The paper's scale (issue 52) where its jobs exist, today's beside it in a lighter style.
  const Data paper = at_scale(d, 20000, 20.0, 20.0, kPaperScaleStallTime);
  const bool both = !paper.jobs.empty();
  bool any = false;
  std::vector<const Job*> drawn;
  for (const Data* data : {&d, &paper}) {
    if (data == &paper && !both) break;
    int colour = 1;
    for (double eps : {0.88, 0.26}) {
      SvgSeries s;
      s.name = std::string(both ? (data == &paper ? "N = 20 000 in 20 d × 20 d, " : "N = 5000 in 10 d × 10 d, ") : "ours, ") +
               "ε = " + fmt_g(eps) + " (mean ± SE over seeds)";
      s.colour = colour;
      s.marker = colour == 1 ? 0 : 2;
      s.light = both && data == &d;
      ++colour;
      for (std::size_t i = 0; i < mus.size(); ++i) {
        const Point pt = point_of(select_readable(*data, scene({{"mu", mus[i]}, {"eps", eps}, {"kn", 2e5}, {"ke_stop", 1e-8}})),
                                  coordination_number);
        if (pt.seeds() == 0) continue;
        s.pts.push_back({static_cast<double>(i), pt.mean, pt.stderr_});
        drawn.insert(drawn.end(), pt.jobs.begin(), pt.jobs.end());
        any = true;
      }
      p.series.push_back(s);
    }
  }
  if (!any) return std::nullopt;
  p.series.push_back({"the paper: 6.144 ± 0.002 (μ = 0), 4.90 (μ = 0.5, ε = 0.88)", {{0, 6.144, 0.002}, {6, 4.90, 0.005}},
                      false, false, 0, 3});
  return ReportFigure{"fig2", "z of the bulk against friction, every done seed of each point: the paper's two stated "
                              "values (black diamonds) with ours" +
                                  std::string(both ? " at the paper's scale, today's 10 d piles lighter beside them" : "") +
                                  ". " + scale_of(drawn) + ".",
                      render_svg(p)};
}

std::optional<ReportFigure> frictionless_limit(const Data& d, bool log_panel) {
  const auto a = hard_sphere_approach(d, 0.0, 0.88, true);
  if (!a) return std::nullopt;
  SvgPlot p;
  p.logx = true;
  p.xlabel = "k_n (mg/d)";
  const double lo = a->pts.front()[0] / 1.5, hi = std::max(a->pts.back()[0] * 1.5, 2e9);
  p.xrange = std::array<double, 2>{1e5, 1e10};
  if (!log_panel) {
    p.title = "Figure 7a: frictionless z against k_n";
    p.ylabel = "z";
    SvgSeries s{"ours, μ = 0 (error bars: pooled seed scatter)", {}, false, false, 1, 0};
    s.pts = a->pts;
    p.series.push_back(s);
    if (a->constrained)
      p.series.push_back({"our fit: z_∞ = " + fmt3(a->z_inf) + ", α_n = " + fmt3(a->alpha),
                          curve(lo, hi, true, [&](double k) { return a->z_inf + a->a * std::pow(k, -a->alpha); }), true,
                          false, 1, 0});
    p.series.push_back({"the paper: z_∞ = 6.01, α_n = 0.498 (ã fitted to our points)",
                        curve(lo, hi, true, [&](double k) { return 6.01 + a->paper_curve_a * std::pow(k, -0.498); }), true,
                        true, 0, 0});
    p.series.push_back({"isostatic z = 6", {{1e5, 6, kNaN}, {1e10, 6, kNaN}}, true, true, 5, 0});
    return ReportFigure{"fig7a", "Frictionless z against stiffness with our fit and the paper's curve.", render_svg(p)};
  }
  if (!a->constrained) return std::nullopt;
  p.title = "Figure 7a on log axes: z − z_∞ (ours) against k_n";
  p.ylabel = "z − z_∞";
  p.logy = true;
  SvgSeries s{"ours, μ = 0, z − " + fmt3(a->z_inf), {}, false, false, 1, 0};
  for (const auto& q : a->pts) s.pts.push_back({q[0], q[1] - a->z_inf, q[2]});
  p.series.push_back(s);
  p.series.push_back({"our fit: slope −" + fmt3(a->alpha),
                      curve(lo, hi, true, [&](double k) { return a->a * std::pow(k, -a->alpha); }), true, false, 1, 0});
  p.series.push_back({"the paper's exponent, slope −0.498 (through our fit at the softest k_n)",
                      curve(lo, hi, true, [&](double k) {
                        const double k0 = a->pts.front()[0];
                        return a->a * std::pow(k0, -a->alpha) * std::pow(k / k0, -0.498);
                      }), true, true, 0, 0});
  return ReportFigure{"fig7a_log", "The approach to the frictionless limit on log axes.", render_svg(p)};
}

std::optional<ReportFigure> frictional_limits(const Data& d) {
  SvgPlot p;
  p.title = "Figure 7b: frictional z against k_n, four [μ, ε] sets";
  p.xlabel = "k_n (mg/d)";
  p.ylabel = "z";
  p.logx = true;
  p.xrange = std::array<double, 2>{1e5, 1e10};
  const std::vector<std::pair<double, double>> sets = {{0.5, 0.88}, {0.5, 0.5}, {0.5, 0.26}, {10.0, 0.26}};
  bool any = false;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const auto [mu, eps] = sets[i];
    SvgSeries s;
    s.colour = static_cast<int>(i) + 1;
    s.marker = static_cast<int>(i);  // the caption's symbols: circles, triangles, squares, diamonds
    const auto pts = points_by(select_readable(d, scene({{"mu", mu}, {"eps", eps}})), "kn", coordination_number);
    for (const auto& [k, pt] : pts) s.pts.push_back({k, pt.mean, pt.stderr_});
    if (s.pts.empty()) continue;
    any = true;
    const auto a = hard_sphere_approach(d, mu, eps, true);
    // (A stream: GCC 12 warns falsely, -Wrestrict, on the string concatenation here.)
    std::ostringstream name;
    name << "[" << fmt_g(mu) << ", " << fmt_g(eps) << "]";
    if (a && a->constrained) name << ": z_∞ = " << fmt3(a->z_inf) << " ± " << fmt3(a->z_inf_err);
    else name << ": fit unconstrained, not drawn";
    s.name = name.str();
    p.series.push_back(s);
    if (a && a->constrained)
      p.series.push_back({"", curve(a->pts.front()[0], 2e9, true, [&](double k) { return a->z_inf + a->a * std::pow(k, -a->alpha); }),
                          true, true, s.colour, 0});
  }
  if (!any) return std::nullopt;
  p.series.push_back({"z = 4 (isostatic with friction)", {{1e5, 4, kNaN}, {1e10, 4, kNaN}}, true, true, 5, 0});
  return ReportFigure{"fig7b", "Frictional z against stiffness (mean ± SE over seeds); a fit is drawn only where the "
                               "points bound its exponent.",
                      render_svg(p)};
}

std::optional<ReportFigure> near_contact(const Data& d) {
  SvgPlot p;
  p.title = "Figure 6: g near contact (k_n = 2·10⁵)";
  p.xlabel = "h = r/d − 1";
  p.ylabel = "g";
  p.logx = p.logy = true;
  p.xrange = std::array<double, 2>{1e-5, 1e-1};
  bool any = false;
  int colour = 1;
  for (double mu : {0.0, 0.5}) {
    const auto jobs = select_readable(d, scene({{"mu", mu}, {"eps", 0.88}, {"kn", 2e5}}));
    const Histogram h = mean_histogram(jobs, "g_near_contact");
    SvgSeries s{"ours, μ = " + fmt_g(mu), {}, false, false, colour, colour == 1 ? 0 : 2};
    ++colour;
    for (std::size_t i = 0; i < h.x.size(); ++i)
      if (h.mean[i] > 0) s.pts.push_back({h.x[i], h.mean[i], h.err[i]});
    if (s.pts.empty()) continue;
    any = true;
    p.series.push_back(s);
  }
  if (!any) return std::nullopt;
  p.series.push_back({"the paper: slope −0.52", curve(1e-4, 1e-1, true, [](double h) { return 0.3 * std::pow(h, -0.52); }),
                      true, true, 0, 0});
  return ReportFigure{"fig6", "The near-contact g (the bins are logarithmic in h; the plotted values are the seed means, "
                              "bins with no pair left out).",
                      render_svg(p)};
}

std::optional<ReportFigure> initial_density(const Data& d) {
  SvgPlot p;
  p.title = "Figure 9: φᶠ against φⁱ (μ = 0.5, ε = 0.88, k_n = 2·10⁵)";
  p.xlabel = "φⁱ";
  p.ylabel = "φᶠ (bulk)";
  const auto pts = points_by(select_readable(d, fig9_scene()), "phi_i", phi_final);
  if (pts.size() < 2) return std::nullopt;
  SvgSeries s{"ours (mean ± SE over seeds)", {}, false, false, 1, 0};
  SvgSeries one{"ours, one seed (no error)", {}, false, false, 2, 2};
  std::vector<const Job*> drawn;
  for (const auto& [x, pt] : pts) {
    (pt.seeds() < 2 ? one : s).pts.push_back({x, pt.mean, pt.stderr_});
    drawn.insert(drawn.end(), pt.jobs.begin(), pt.jobs.end());
  }
  p.series.push_back(s);
  if (!one.pts.empty()) p.series.push_back(one);
  const auto f = packing_against_phi_i(d, true);
  if (f)
    p.series.push_back({"our fit: " + fmt3(f->A) + " + " + fmt3(f->B) + " exp(−" + fmt_g(std::round(f->C * 10) / 10) + " φⁱ)",
                        curve(0, 0.32, false, [&](double x) { return f->A + f->B * std::exp(-f->C * x); }), true, false, 1, 0});
  p.series.push_back({"the paper: 0.5778 + 0.0567 exp(−4.3 φⁱ)",
                      curve(0, 0.32, false, [](double x) { return 0.5778 + 0.0567 * std::exp(-4.3 * x); }), true, true, 0, 0});
  return ReportFigure{"fig9", "The final packing fraction against the initial one, with the paper's empirical fit; every "
                              "done seed of each point. " + scale_of(drawn) + ".",
                      render_svg(p)};
}

}  // namespace

std::vector<ReportFigure> report_figures(const Data& d) {
  std::vector<ReportFigure> out;
  const std::vector<std::function<std::optional<ReportFigure>()>> makers = {
      [&] { return friction_sweep(d); },           [&] { return near_contact(d); },
      [&] { return frictionless_limit(d, false); }, [&] { return frictionless_limit(d, true); },
      [&] { return frictional_limits(d); },         [&] { return initial_density(d); }};
  for (const auto& make : makers) {
    try {
      if (auto f = make()) out.push_back(std::move(*f));
    } catch (const std::exception&) {
      // (The claims that read the same jobs say why they are open.)
    }
  }
  return out;
}

}  // namespace granstudy::report
