// The accuracy figure: binary-collision errors, and the pile's z and φᶠ minus the finest setting's (paired by
// seed, 90 % t-intervals, the report's tolerance band), against wall time, for the time step, skin and KE-check cadence.
#include "figures/plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include <boost/math/distributions/students_t.hpp>

#include "engine/collision.hpp"
#include "engine/restitution.hpp"

namespace granstudy::figures {

// A head-on grain-grain collision at this dt_factor: relative errors of eps
// and t_col against docs/model.md, averaged over 8 phases of the time step.
namespace {
std::pair<double, double> collision_errors(double dt_factor, double eps, double kn) {
  SimParams p;
  p.kn = kn;
  p.eps = eps;
  p.dt_factor = dt_factor;
  const double t_exact = collision_time(kn, p.gamma_n_effective());
  double e_err = 0, t_err = 0;
  constexpr int phases = 8;
  for (int k = 0; k < phases; ++k) {
    HeadOnCollision setup;  // two grains approaching at 1 d/sqrt(d/g) along x
    setup.gap = 0.002 + p.dt() * k / phases;
    const MeasuredCollision c = measure_collision(p, setup);
    e_err += std::fabs(c.eps / eps - 1) / phases;
    t_err += std::fabs(c.t_col / t_exact - 1) / phases;
  }
  return {e_err, t_err};
}

// The tolerances the report judges a setting by (docs/reproduction.md "Speed
// against error": the saturation claims' ±0.02 in z and ±0.001 in φᶠ).
constexpr double kZTolerance = 0.02, kPhiTolerance = 0.001;

// A paired difference's bar: the two-sided 90 % t-interval's half-width on n − 1
// degrees of freedom, as the report's equivalence test reads it (none with one seed).
double half_width_90(double stderr_, double seeds) {
  if (!(seeds >= 2) || !std::isfinite(stderr_)) return NAN;
  return boost::math::quantile(boost::math::students_t_distribution<double>(seeds - 1), 0.95) * stderr_;
}

// The band as two more curves of a plot command: ", 0.02 title ..., -0.02 notitle".
std::string tolerance_band(double tolerance) {
  return ", " + fmt(tolerance, "%g") + " title 'tolerance ±" + fmt(tolerance, "%g") + "' dt 2 lc rgb '#777777', " +
         fmt(-tolerance, "%g") + " notitle dt 2 lc rgb '#777777'";
}

// A panel's y range: every point with its bar, and the whole band with a margin (autoscale would cut it).
std::string y_range(const std::vector<Series>& series, double tolerance) {
  double lo = -1.5 * tolerance, hi = 1.5 * tolerance;
  for (const auto& s : series)
    for (const auto& [x, y, e] : s.pts) {
      const double bar = std::isfinite(e) ? e : 0.0;
      lo = std::min(lo, y - 1.1 * bar), hi = std::max(hi, y + 1.1 * bar);
    }
  return "set yrange [" + fmt(lo, "%.4g") + ":" + fmt(hi, "%.4g") + "]\n";
}

}  // namespace

bool accuracy(Context& cx) {
  Table t = run_query(cx.db, query_text("accuracy"), cx.study, cx.second_study);
  if (t.rows() == 0) return false;
  // Add the binary-collision errors of each row's dt_factor (eps = 0.88, k_n = 2e5).
  t.columns.push_back("collision_eps_err");
  t.columns.push_back("collision_tcol_err");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const auto [ee, te] = collision_errors(t.at(r, "dt_factor"), 0.88, 2e5);
    t.num[r].emplace_back(ee);
    t.num[r].emplace_back(te);
    t.text[r].push_back(nlohmann::json(ee).dump());
    t.text[r].push_back(nlohmann::json(te).dump());
  }
  write_csv(cx.dir / "accuracy.csv", t);
  // The finest setting: the smallest dt_factor at the default skin and cadence (the query's reference).
  const auto default_knobs = [&](std::size_t r) { return t.at(r, "skin") == 0.1 && t.at(r, "ke_check_every") == 1000; };
  double finest_dt = INFINITY;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (default_knobs(r)) finest_dt = std::min(finest_dt, t.at(r, "dt_factor"));
  std::vector<Series> collision(2), dz(3), dphi(3);
  collision[0].title = "|{/Symbol e} error| (binary collision)";
  collision[1].title = "|t_{col} error| (binary collision)";
  const char* knob_titles[3] = {"dt\\_factor", "skin", "KE-check cadence"};
  for (int k = 0; k < 3; ++k) dz[k].title = dphi[k].title = knob_titles[k];
  std::ostringstream labels;
  struct Tag {
    double w, dz;
    std::string text;
  };
  std::vector<Tag> tags;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double w = t.at(r, "wall_s");
    const bool dt_row = default_knobs(r);
    if (dt_row) {
      collision[0].pts.push_back({w, t.at(r, "collision_eps_err"), NAN});
      collision[1].pts.push_back({w, t.at(r, "collision_tcol_err"), NAN});
    }
    if (dt_row && t.at(r, "dt_factor") == finest_dt) continue;  // the reference itself
    const int k = dt_row ? 0 : t.at(r, "skin") != 0.1 ? 1 : 2;
    const double seeds = t.at(r, "seeds");
    dz[k].pts.push_back({w, t.at(r, "dz"), half_width_90(t.at(r, "dz_stderr"), seeds)});
    dphi[k].pts.push_back({w, t.at(r, "dphi_f"), half_width_90(t.at(r, "dphi_f_stderr"), seeds)});
    std::string lab = dt_row ? "dt " + fmt(t.at(r, "dt_factor"), "%g")
                      : k == 1 ? "skin " + fmt(t.at(r, "skin"), "%g")
                               : "check " + fmt(t.at(r, "ke_check_every"), "%g");
    tags.push_back({w, t.at(r, "dz"), lab});
  }
  // Settings whose wall times are close would print over each other: stack
  // their labels a line apart (in order of wall time), with a thin leader.
  std::sort(tags.begin(), tags.end(), [](const Tag& a, const Tag& b) { return a.w < b.w; });
  int stacked = 0;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    stacked = i > 0 && tags[i].w < 1.25 * tags[i - 1].w ? stacked + 1 : 0;
    labels << "set label " << quote(tags[i].text) << " at " << tags[i].w << "," << tags[i].dz << " offset 0.6,"
           << fmt(0.6 + 1.1 * stacked, "%.1f") << " font ',9' front\n";
  }
  // Empty knobs drop out (a study of time steps alone); the .dat keeps their order.
  const auto drawn = [](std::vector<Series> v) {
    v.erase(std::remove_if(v.begin(), v.end(), [](const Series& s) { return s.pts.empty(); }), v.end());
    return v;
  };
  dz = drawn(dz), dphi = drawn(dphi);
  write_dat(cx.dir / "accuracy_collision.dat", collision);
  write_dat(cx.dir / "accuracy_dz.dat", dz);
  write_dat(cx.dir / "accuracy_dphi.dat", dphi);
  std::ostringstream b;
  b << "set multiplot layout 1,3 title " << quote(scale_caption(t) + " (the finest: dt\\_factor " + fmt(finest_dt, "%g") + ")")
    << "\nset grid\nset logscale xy\nset xlabel 'wall time per job (s)'\n"
    << "set ylabel 'relative error'\nset key top right\nset title 'binary collision vs dt\\_factor'\n"
    << "plot " << plot_series("accuracy_collision.dat", collision, "linespoints", false) << "\n"
    << "unset logscale y\nset key bottom right\n";
  if (dz.empty()) {
    b << "unset logscale\nset xrange [0:1]\nset yrange [0:1]\nset label 'only the finest setting is done' at 0.3, 0.5\n"
         "plot -1 notitle\nplot -1 notitle";
  } else {
    // (An explicit range: gnuplot samples the band's lines over the data's range, not the axis's.)
    double lo = INFINITY, hi = 0;
    for (std::size_t r = 0; r < t.rows(); ++r) lo = std::min(lo, t.at(r, "wall_s")), hi = std::max(hi, t.at(r, "wall_s"));
    b << "set xrange [" << fmt(lo / 1.5, "%.4g") << ":" << fmt(hi * 1.5, "%.4g") << "]\n";
    b << "set ylabel 'z - z_{finest}'\nset title 'z: paired by seed, bars = 90 % t-interval'\n" << labels.str()
      << y_range(dz, kZTolerance) << "plot " << plot_series("accuracy_dz.dat", dz, "yerrorbars", true)
      << tolerance_band(kZTolerance) << "\nunset label\n"
      << "set ylabel '{/Symbol f}^f - {/Symbol f}^f_{finest}'\nset title '{/Symbol f}^f: paired by seed, bars = 90 % t-interval'\n"
      << y_range(dphi, kPhiTolerance) << "plot " << plot_series("accuracy_dphi.dat", dphi, "yerrorbars", true)
      << tolerance_band(kPhiTolerance);
  }
  b << "\nunset multiplot";
  write_and_plot(cx.opt, "accuracy", b.str(), "1900,600");
  return true;
}

}  // namespace granstudy::figures
