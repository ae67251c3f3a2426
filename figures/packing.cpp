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
  // The --beside study: its curves and mu = 0 points, lighter, the mu = 0 ones outside ours.
  const Table bt = beside_to_csv(cx, name);
  std::vector<Series> beside = group(bt, "eps", "mu", col, col + "_stderr",
                                     [](double e) { return "{/Symbol e} = " + fmt(e, "%g"); },
                                     [&](std::size_t r) { return bt.at(r, "mu") > 0; });
  const std::size_t beside_curves = beside.size();
  for (std::size_t r = 0; r < bt.rows(); ++r)
    if (bt.at(r, "mu") == 0) {
      Series s;
      s.title = "{/Symbol m} = 0, {/Symbol e} = " + fmt(bt.at(r, "eps"), "%g") + ": " + fmt(bt.at(r, col), "%.4f");
      s.pts.push_back({kMuZeroAt * (beside.size() == beside_curves ? 0.62 : 1.6), bt.at(r, col), bt.at(r, col + "_stderr")});
      s.colour = default_colour(beside.size() - beside_curves);  // its eps's colour, as ours (lc k + 1)
      beside.push_back(s);
    }
  make_beside(beside, pile_label(bt));
  if (!beside.empty()) write_dat(cx.dir / (name + "-beside.dat"), beside);
  std::ostringstream b;
  b << "set datafile missing 'nan'\nset logscale x\nset xrange [1.5e-4:20]\n"
    << "set xtics add ('0' " << fmt(kMuZeroAt, "%g") << ")\n"
    << "set arrow from first 6e-4, graph 0 to first 6e-4, graph 1 nohead lw 2 dt 3 lc 'gray40'\n"
    << "set offsets 0, 0, graph 0.05, graph 0.05\n"
    << "set title " << quote(scale_caption(t) + ", " + grains_caption(t) + beside_caption(bt)) << "\n"
    << "set xlabel '{/Symbol m} (0: left of the dotted break)'\nset ylabel '" << ylabel
    << "'\nset key outside bottom center vertical maxrows " << (beside.empty() ? 4 : 5) << "\nset grid\n"
    << "$paper << EOD\n" << fmt(kMuZeroAt, "%g") << " " << paper_mu0 << "\n0.5 " << paper_mu05 << "\nEOD\n"
    << "plot ";
  // (Each clause that has something to draw: a study may hold only mu = 0, or no mu = 0.)
  std::vector<std::string> clauses;
  if (!curves.empty()) clauses.push_back(plot_series(name + ".dat", curves, "yerrorlines", true));
  for (std::size_t k = 0; k < mu0.size(); ++k)
    clauses.push_back("'" + name + ".dat' index " + std::to_string(curves.size() + k) +
                      " using 1:2:3 with yerrorbars pt " + (k == 0 ? "7" : "5") + " ps 1.2 lc " +
                      std::to_string(k + 1) + " title " + quote(mu0[k].title));
  if (!beside.empty()) clauses.push_back(plot_beside(name + "-beside.dat", beside, "yerrorlines", true));
  // (An open triangle: a point of ours under the paper's stays visible.)
  clauses.push_back("$paper using 1:2 with points pt 8 ps 2.2 lw 2 lc 'black' title " +
                    quote("paper: " + paper_mu0_label + "; {/Symbol m} = 0.5, {/Symbol e} = 0.88: " + fmt(paper_mu05, "%g")));
  for (std::size_t k = 0; k < clauses.size(); ++k) b << (k ? ", \\\n     " : "") << clauses[k];
  write_and_plot(cx.opt, name, b.str(), beside.empty() ? "900,650" : "1100,800");  // (room for the longer key)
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
  const Table bt = beside_to_csv(cx, "fig4");
  auto beside = group(bt, "mu", "contacts", "P", "P_stderr", mu_title);
  colour_by_mu(beside);
  make_beside(beside, pile_label(bt));
  if (!beside.empty()) write_dat(cx.dir / "fig4-beside.dat", beside);
  std::ostringstream b;
  b << "set xlabel 'contacts z of a bulk grain'\nset ylabel 'P(z)'\nset xrange [-0.5:12.5]\nset xtics 1\n"
    << "set grid\nset key top right\nset title "
    << quote("P(z) of bulk grains, " + scale_caption(t) + ", " + grains_caption(t) + ", {/Symbol e} = 0.88" +
             beside_caption(bt))
    << "\nplot " << plot_series("fig4.dat", curves, "yerrorlines", true);
  if (!beside.empty()) b << ", \\\n     " << plot_beside("fig4-beside.dat", beside, "yerrorlines", true);
  write_and_plot(cx.opt, "fig4", b.str(), beside.empty() ? "900,650" : "1150,700");  // (the two scales' title)
  return true;
}

bool fig5(Context& cx) {
  const Table t = query_to_csv(cx, "fig5");
  if (t.rows() == 0) return false;
  auto curves = group(t, "mu", "r", "g", "", mu_title);
  colour_by_mu(curves);
  // Offset the curves by 2 per mu for readability, as such plots usually are
  // (a --beside curve by its mu's offset here).
  const auto offset_of = [&](double mu) {
    for (std::size_t s = 0; s < curves.size(); ++s)
      if (curves[s].key == mu) return 2.0 * static_cast<double>(s);
    return std::numeric_limits<double>::quiet_NaN();  // a mu not drawn here: not drawn beside either
  };
  for (std::size_t s = 0; s < curves.size(); ++s) {
    for (auto& p : curves[s].pts) p[1] += 2.0 * static_cast<double>(s);
    curves[s].title += s ? " (+" + std::to_string(2 * s) + ")" : "";
  }
  write_dat(cx.dir / "fig5.dat", curves);
  const Table bt = beside_to_csv(cx, "fig5");
  std::vector<Series> beside;
  for (Series& c : group(bt, "mu", "r", "g", "", mu_title)) {
    const double off = offset_of(c.key);
    if (std::isnan(off)) continue;
    for (auto& p : c.pts) p[1] += off;
    beside.push_back(std::move(c));
  }
  colour_by_mu(beside);
  make_beside(beside, pile_label(bt));
  if (!beside.empty()) write_dat(cx.dir / "fig5-beside.dat", beside);
  std::ostringstream b;
  b << "set xlabel 'r / d'\nset ylabel 'g(r) (curves offset by 2)'\nset xrange [0.8:3]\nset grid\n"
    << "set arrow from sqrt(3), graph 0 to sqrt(3), graph 1 nohead dt 3 lc 'gray'\n"
    << "set arrow from 2, graph 0 to 2, graph 1 nohead dt 3 lc 'gray'\n"
    << "set label '√3 d' at sqrt(3), graph 0.95 offset -4,0\nset label '2 d' at 2, graph 0.95 offset 0.5,0\n"
    << "set title " << quote("g(r) of bulk grains, " + scale_caption(t) + ", " + grains_caption(t) + ", {/Symbol e} = 0.88" +
             beside_caption(bt))
    << "\nplot " << plot_series("fig5.dat", curves, "lines", false);
  if (!beside.empty()) b << ", \\\n     " << plot_beside("fig5-beside.dat", beside, "lines", false);
  write_and_plot(cx.opt, "fig5", b.str(), beside.empty() ? "900,650" : "1150,700");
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
  const Table bt = beside_to_csv(cx, "fig8");
  auto zeta_beside = group(bt, "mu", "x", "p_over_max", "p_over_max_stderr", mu_title,
                           [&](std::size_t r) { return bt.str(r, "kind") == "zeta"; });
  auto ratio_beside = group(bt, "mu", "x", "p", "p_stderr", mu_title,
                            [&](std::size_t r) { return bt.str(r, "kind") == "ft_over_fn"; });
  for (auto* s : {&zeta_beside, &ratio_beside}) {
    colour_by_mu(*s);
    make_beside(*s, pile_label(bt));
  }
  if (!zeta_beside.empty()) write_dat(cx.dir / "fig8-beside.dat", zeta_beside);
  if (!ratio_beside.empty()) write_dat(cx.dir / "fig8_ratio-beside.dat", ratio_beside);
  const auto also = [](const std::string& dat, const std::vector<Series>& s) {
    return s.empty() ? std::string() : ", \\\n     " + plot_beside(dat, s, "yerrorlines", true);
  };
  std::ostringstream b;
  b << "set multiplot layout 1,2 title " << quote(scale_caption(t) + ", " + grains_caption(t) + ", {/Symbol e} = 0.88" + beside_caption(bt))
    << "\nset grid\nset key outside bottom center horizontal\nset bars small\n"
    << "set xlabel '{/Symbol z} = F_t / ({/Symbol m} F_n)'\nset ylabel 'P({/Symbol z}) / max'\nset xrange [0:1.02]\n"
    << "set title 'P({/Symbol z}) of bulk contacts at each {/Symbol m} (seed means ± SE)'\n"
    << "plot " << plot_series("fig8.dat", zeta, "yerrorlines", true) << also("fig8-beside.dat", zeta_beside) << "\n"
    // A log axis for the tail above F_t/F_n = 1, where μ ≥ 1 piles differ (empty bins are not drawn).
    << "set xlabel 'F_t / F_n'\nset ylabel 'fraction of bulk contacts'\nset xrange [0:2]\nset logscale y\n"
    << "set format y '10^{%L}'\nset title 'P(F_t / F_n) of bulk contacts at each {/Symbol m} (log scale)'\n"
    << "plot " << plot_series("fig8_ratio.dat", ratio, "yerrorlines", true) << also("fig8_ratio-beside.dat", ratio_beside)
    << "\nunset multiplot";
  write_and_plot(cx.opt, "fig8", b.str(), "1300,600");
  return true;
}

}  // namespace granstudy::figures
