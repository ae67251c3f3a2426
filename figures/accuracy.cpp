// The accuracy figure: packing and binary-collision errors against the time step, skin and KE-check interval.
#include "figures/plot.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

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
  std::vector<Series> collision(2), packing(2);
  collision[0].title = "|{/Symbol e} error| (binary collision)";
  collision[1].title = "|t_{col} error| (binary collision)";
  packing[0].title = "|z - z_{finest}|";
  packing[1].title = "|{/Symbol f}^f - {/Symbol f}^f_{finest}| × 10";
  std::ostringstream labels;
  struct Tag {
    double w, dz;
    std::string text;
  };
  std::vector<Tag> tags;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double w = t.at(r, "wall_s");
    const bool dt_row = t.at(r, "skin") == 0.1 && t.at(r, "ke_check_every") == 1000;
    if (dt_row) {
      collision[0].pts.push_back({w, t.at(r, "collision_eps_err"), NAN});
      collision[1].pts.push_back({w, t.at(r, "collision_tcol_err"), NAN});
    }
    // The finest setting is the reference itself: no deviation to show on log axes.
    if (t.at(r, "dz") == 0.0 && t.at(r, "dphi_f") == 0.0) continue;
    packing[0].pts.push_back({w, std::fabs(t.at(r, "dz")), t.at(r, "z_stderr")});
    packing[1].pts.push_back({w, 10 * std::fabs(t.at(r, "dphi_f")), 10 * t.at(r, "phi_f_stderr")});
    std::string lab = dt_row ? "dt " + fmt(t.at(r, "dt_factor"), "%g")
                      : t.at(r, "skin") != 0.1 ? "skin " + fmt(t.at(r, "skin"), "%g")
                                               : "check " + fmt(t.at(r, "ke_check_every"), "%g");
    tags.push_back({w, std::max(std::fabs(t.at(r, "dz")), 1e-4), lab});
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
  write_dat(cx.dir / "accuracy_collision.dat", collision);
  write_dat(cx.dir / "accuracy_packing.dat", packing);
  std::ostringstream b;
  b << "set multiplot layout 1,2\nset grid\nset logscale xy\nset xlabel 'wall time per job (s)'\n"
    << "set ylabel 'relative error'\nset key top right\nset title 'binary collision vs dt\\_factor (0.01 ... 0.2)'\n"
    << "plot " << plot_series("accuracy_collision.dat", collision, "linespoints", false) << "\n"
    << "set ylabel 'deviation from the finest setting'\nset title 'pile: error bars = seed standard error'\n"
    << labels.str();
  if (packing[0].pts.empty())
    b << "unset logscale\nset xrange [0:1]\nset yrange [0:1]\nset label 'only the finest setting is done' at 0.3, 0.5\nplot -1 notitle";
  else
    b << "plot " << plot_series("accuracy_packing.dat", packing, "yerrorbars", true);
  b << "\nunset multiplot";
  write_and_plot(cx.opt, "accuracy", b.str(), "1300,600");
  return true;
}

}  // namespace granstudy::figures
