// The packing against friction: figures 2 (z), 3 (phi_f), 4 (P(z)), 5 (z(height)), 8 (force ratios).
#include "figures/plot.hpp"

#include <sstream>

namespace granstudy::figures {

// z or phi_f against mu (figures 2 and 3). mu = 0 cannot sit on the log axis:
// its points (ours and the paper's value) are drawn at x = kMuZeroAt, a tick
// labelled "0" left of the smallest mu run, the axis broken there by a gap.
namespace {
constexpr double kMuZeroAt = 3e-4;

bool figure_vs_mu(Context& cx, const std::string& name, const std::string& col, const std::string& ylabel,
                  double paper_mu0, const std::string& paper_mu0_label, double paper_mu05) {
  const Table t = query_to_csv(cx, name);
  if (t.rows() == 0) return false;
  std::vector<Series> curves = group(t, "eps", "mu", col, col + "_stderr",
                                     [](double e) { return "{/Symbol e} = " + fmt(e, "%g"); },
                                     [&](std::size_t r) { return t.at(r, "mu") > 0; });
  // The mu = 0 points, one series per eps in the same order (and colour) as the curves.
  std::vector<Series> mu0;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.at(r, "mu") == 0) {
      Series s;
      s.title = "ours, {/Symbol m} = 0, {/Symbol e} = " + fmt(t.at(r, "eps"), "%g") + ": " + fmt(t.at(r, col), "%.4f");
      // (Ours either side of the paper's diamond, so that none hides another.)
      s.pts.push_back({kMuZeroAt * (mu0.empty() ? 0.8 : 1.25), t.at(r, col), t.at(r, col + "_stderr")});
      mu0.push_back(s);
    }
  std::vector<Series> all = curves;
  all.insert(all.end(), mu0.begin(), mu0.end());
  write_dat(cx.dir / (name + ".dat"), all);
  std::ostringstream b;
  b << "set datafile missing 'nan'\nset logscale x\nset xrange [1.5e-4:20]\n"
    << "set xtics add ('0' " << fmt(kMuZeroAt, "%g") << ")\n"
    << "set arrow from first 6e-4, graph 0 to first 6e-4, graph 1 nohead lw 2 dt 3 lc 'gray40'\n"
    << "set offsets 0, 0, graph 0.05, graph 0.05\n"
    << "set title " << quote(scale_caption(t) + ", k_n = 2·10^{5}, {/Symbol f}^i = 0.13") << "\n"
    << "set xlabel '{/Symbol m} (0: left of the dotted break)'\nset ylabel '" << ylabel
    << "'\nset key outside bottom center vertical maxrows 4\nset grid\n"
    << "$paper << EOD\n" << fmt(kMuZeroAt, "%g") << " " << paper_mu0 << "\n0.5 " << paper_mu05 << "\nEOD\n"
    << "plot " << plot_series(name + ".dat", curves, "yerrorlines", true);
  for (std::size_t k = 0; k < mu0.size(); ++k)
    b << ", \\\n     '" << name << ".dat' index " << curves.size() + k << " using 1:2:3 with yerrorbars pt "
      << (k == 0 ? 7 : 5) << " ps 1.2 lc " << k + 1 << " title " << quote(mu0[k].title);
  b << ", \\\n     $paper using 1:2 with points pt 9 ps 2 lc 'black' title "
    << quote("paper: " + paper_mu0_label + "; {/Symbol m} = 0.5, {/Symbol e} = 0.88: " + fmt(paper_mu05, "%g"));
  write_and_plot(cx.opt, name, b.str());
  return true;
}

}  // namespace

bool fig2(Context& cx) {
  return figure_vs_mu(cx, "fig2", "z", "z (bulk coordination number)", 6.144, "{/Symbol m} = 0: 6.144", 4.90);
}

bool fig3(Context& cx) {
  return figure_vs_mu(cx, "fig3", "phi_f", "{/Symbol f}^f (bulk packing fraction)", 0.64,
                      "{/Symbol m} = 0: 0.64 (random close packing)", 0.61);
}

bool fig4(Context& cx) {
  const Table t = query_to_csv(cx, "fig4");
  if (t.rows() == 0) return false;
  auto curves = group(t, "mu", "contacts", "P", "P_stderr", mu_title);
  colour_by_mu(curves);
  write_dat(cx.dir / "fig4.dat", curves);
  std::ostringstream b;
  b << "set xlabel 'contacts z of a bulk grain'\nset ylabel 'P(z)'\nset xrange [-0.5:12.5]\nset xtics 1\n"
    << "set grid\nset key top right\nset title 'P(z), k_n = 2·10^5, {/Symbol e} = 0.88 (paper: shifts to lower z with "
       "{/Symbol m}, shape kept; z = 2 appears at {/Symbol m} = 0.5)'\n"
    << "plot " << plot_series("fig4.dat", curves, "yerrorlines", true);
  write_and_plot(cx.opt, "fig4", b.str());
  return true;
}

bool fig5(Context& cx) {
  const Table t = query_to_csv(cx, "fig5");
  if (t.rows() == 0) return false;
  auto curves = group(t, "mu", "r", "g", "", mu_title);
  colour_by_mu(curves);
  // Offset the curves by 2 per mu for readability, as such plots usually are.
  for (std::size_t s = 0; s < curves.size(); ++s) {
    for (auto& p : curves[s].pts) p[1] += 2.0 * static_cast<double>(s);
    curves[s].title += s ? " (+" + std::to_string(2 * s) + ")" : "";
  }
  write_dat(cx.dir / "fig5.dat", curves);
  std::ostringstream b;
  b << "set xlabel 'r / d'\nset ylabel 'g(r) (curves offset by 2)'\nset xrange [0.8:3]\nset grid\n"
    << "set arrow from sqrt(3), graph 0 to sqrt(3), graph 1 nohead dt 3 lc 'gray'\n"
    << "set arrow from 2, graph 0 to 2, graph 1 nohead dt 3 lc 'gray'\n"
    << "set label '√3 d' at sqrt(3), graph 0.95 offset -4,0\nset label '2 d' at 2, graph 0.95 offset 0.5,0\n"
    << "set title 'g(r): split second peak at √3 d and 2 d; secondary peaks weaken with {/Symbol m}'\n"
    << "plot " << plot_series("fig5.dat", curves, "lines", false);
  write_and_plot(cx.opt, "fig5", b.str());
  return true;
}

bool fig8(Context& cx) {
  const Table t = query_to_csv(cx, "fig8");
  if (t.rows() == 0) return false;
  // Error bars: the standard error over seeds of each bin.
  auto zeta = group(t, "mu", "x", "p_over_max", "p_over_max_stderr", mu_title,
                    [&](std::size_t r) { return t.str(r, "kind") == "zeta"; });
  auto ratio = group(t, "mu", "x", "p", "p_stderr", mu_title,
                     [&](std::size_t r) { return t.str(r, "kind") == "ft_over_fn"; });
  colour_by_mu(zeta);
  colour_by_mu(ratio);
  write_dat(cx.dir / "fig8.dat", zeta);
  write_dat(cx.dir / "fig8_ratio.dat", ratio);
  std::ostringstream b;
  b << "set multiplot layout 1,2\nset grid\nset key outside bottom center horizontal\nset bars small\n"
    << "set xlabel '{/Symbol z} = F_t / ({/Symbol m} F_n)'\nset ylabel 'P({/Symbol z}) / max'\nset xrange [0:1.02]\n"
    << "set title 'P({/Symbol z}) of bulk contacts at each {/Symbol m} (seed means ± SE)'\n"
    << "plot " << plot_series("fig8.dat", zeta, "yerrorlines", true) << "\n"
    // A log axis for the tail above F_t/F_n = 1, where μ ≥ 1 piles differ (empty bins are not drawn).
    << "set xlabel 'F_t / F_n'\nset ylabel 'fraction of bulk contacts'\nset xrange [0:2]\nset logscale y\n"
    << "set format y '10^{%L}'\nset title 'P(F_t / F_n) of bulk contacts at each {/Symbol m} (log scale)'\n"
    << "plot " << plot_series("fig8_ratio.dat", ratio, "yerrorlines", true) << "\nunset multiplot";
  write_and_plot(cx.opt, "fig8", b.str(), "1300,600");
  return true;
}

}  // namespace granstudy::figures
