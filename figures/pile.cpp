// One pile: figure 1 (side views of the initial and the settled pile) and figure 9 (profiles in height).
#include "figures/plot.hpp"

#include "db/stored_values.hpp"

#include <sstream>

#include "engine/scene.hpp"
#include "engine/lammps_io.hpp"
#include "figures/fit.hpp"
#include "common/files.hpp"

namespace granstudy::figures {

bool fig9(Context& cx) {
  const Table t = query_to_csv(cx, "fig9");
  if (t.rows() == 0) return false;
  // Points of one seed (no error bar) are drawn apart, hollow, and said.
  Series phi, z, phi_one, z_one;
  phi.title = "ours, {/Symbol f}^f (mean ± SE over seeds)";
  z.title = "ours, z (mean ± SE over seeds)";
  phi_one.title = "one seed: no error bar";
  z_one.title = "one seed: no error bar";
  std::vector<double> x, y, e;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const bool one = t.at(r, "seeds") < 2;
    (one ? phi_one : phi).pts.push_back({t.at(r, "phi_i"), t.at(r, "phi_f"), t.at(r, "phi_f_stderr")});
    (one ? z_one : z).pts.push_back({t.at(r, "phi_i"), t.at(r, "z"), t.at(r, "z_stderr")});
    x.push_back(t.at(r, "phi_i"));
    y.push_back(t.at(r, "phi_f"));
    e.push_back(t.at(r, "phi_f_stderr"));
  }
  std::string fit_line;
  if (x.size() >= 4) {
    const Fit f = fit_exp_decay(x, y, e);
    cx.fits["fig9"] = {{"A", f.value[0]}, {"A_err", f.error[0]}, {"B", f.value[1]}, {"B_err", f.error[1]},
                       {"C", f.value[2]}, {"C_err", f.error[2]}, {"points", x.size()}};
    std::fprintf(cx.opt.out, "fig9: phi_f = A + B exp(-C phi_i): %s\n", describe(f, {"A", "B", "C"}).c_str());
    fit_line = ", \\\n     " + fmt(f.value[0], "%.10g") + " + " + fmt(f.value[1], "%.10g") + "*exp(-" +
               fmt(f.value[2], "%.10g") + "*x) with lines lw 2 lc 1 title " +
               quote("fit: " + fmt(f.value[0], "%.4f") + " + " + fmt(f.value[1], "%.4f") + " exp(-" +
                     fmt(f.value[2], "%.2f") + " {/Symbol f}^i)");
  }
  write_dat(cx.dir / "fig9.dat", {phi, z, phi_one, z_one});
  // The --beside study: its phi_f and z against phi_i, lighter.
  const Table bt = beside_to_csv(cx, "fig9");
  std::vector<Series> beside(2);
  beside[0].title = "{/Symbol f}^f";
  beside[1].title = "z";
  beside[0].colour = beside[1].colour = "";
  for (std::size_t r = 0; r < bt.rows(); ++r) {
    beside[0].pts.push_back({bt.at(r, "phi_i"), bt.at(r, "phi_f"), bt.at(r, "phi_f_stderr")});
    beside[1].pts.push_back({bt.at(r, "phi_i"), bt.at(r, "z"), bt.at(r, "z_stderr")});
  }
  make_beside(beside, pile_label(bt));  // gnuplot's colours 1 and 2, as ours
  if (bt.rows() > 0) write_dat(cx.dir / "fig9-beside.dat", beside);
  const auto also = [&](std::size_t k) {
    return bt.rows() == 0 ? std::string()
                          : ", \\\n     " + plot_beside("fig9-beside.dat", {beside[k]}, "yerrorlines", true, k);
  };
  const auto singles = [](int index, int lc, const Series& s) {
    return s.pts.empty() ? std::string()
                         : ", \\\n     'fig9.dat' index " + std::to_string(index) + " using 1:2 with points pt 6 ps 1.5 lc " +
                               std::to_string(lc) + " title " + quote(s.title);
  };
  std::ostringstream b;
  b << "set multiplot layout 1,2 title "
    << quote(scale_caption(t) + "; {/Symbol m} = 0.5, {/Symbol e} = 0.88, k_n = 2·10^{5}" + beside_caption(bt))
    << "\nset grid\nset xlabel '{/Symbol f}^i'\nset xrange [0:0.32]\n"
    << "set ylabel '{/Symbol f}^f'\nset key top right\n"
    << "plot 'fig9.dat' index 0 using 1:2:3 with yerrorbars pt 7 lc 1 title " << quote(phi.title) << singles(2, 1, phi_one)
    << fit_line << also(0) << ", \\\n     0.5778 + 0.0567*exp(-4.3*x) with lines dt 2 lw 2 lc 'black' title "
       "'paper: 0.5778 + 0.0567 exp(-4.3 {/Symbol f}^i)'\n"
    << "set ylabel 'z'\nplot 'fig9.dat' index 1 using 1:2:3 with yerrorlines pt 7 lc 2 title " << quote(z.title)
    << singles(3, 2, z_one) << also(1) << "\nunset multiplot";
  write_and_plot(cx.opt, "fig9", b.str(), "1300,550");
  return true;
}

// Figure 1: side views of the initial and the settled pile of one job
// (mu = 0.5, eps = 0.88, seed 1 of study fig2), a slab 2 d thick in y.
bool fig1(Context& cx) {
  db::Stmt pick = cx.db.prepare(query_text("fig1"));
  pick.bind_named(":study", cx.study);
  if (!pick.step()) return false;
  const std::string job = pick.text(0);
  const SimParams p = params_from_json(db::stored_params(pick.text(1), job));
  const double Ly = pick.real(2);
  const GrainState initial = p.start.empty() ? build_scene(p) : read_lammps_data(p.start);
  std::ostringstream csv;
  csv.precision(17);
  csv << "state,id,type,x,y,z,radius\n";
  std::ostringstream dat;
  dat.precision(17);
  const double y0 = 0.5 * Ly - 1.0, y1 = 0.5 * Ly + 1.0;
  for (int pass = 0; pass < 2; ++pass) {
    dat << "# " << (pass ? "final" : "initial") << " grains, then bed\n";
    for (int type = 1; type <= 2; ++type) {
      if (pass == 0) {
        for (std::size_t i = 0; i < initial.size(); ++i) {
          if ((initial.is_bed(i) ? 2 : 1) != type) continue;
          const Vec3& q = initial.x[i];
          if (q.y < y0 || q.y > y1) continue;
          csv << "initial," << initial.tag[i] + 1 << "," << type << "," << q.x << "," << q.y << "," << q.z << ","
              << initial.radius[i] << "\n";
          dat << q.x << " " << q.z << " " << initial.radius[i] << "\n";
        }
      } else {
        db::Stmt g = cx.db.prepare(query_text("fig1_slice"));
        g.bind(1, job).bind(2, type).bind(3, y0).bind(4, y1);
        while (g.step()) {
          csv << "final," << g.int64(0) << "," << type << "," << g.real(1) << "," << g.real(2) << "," << g.real(3)
              << "," << g.real(4) << "\n";
          dat << g.real(1) << " " << g.real(3) << " " << g.real(4) << "\n";
        }
      }
      dat << "\n\n";
    }
  }
  common::write_atomically((cx.dir / "fig1.csv").string(), csv.str());
  common::write_atomically((cx.dir / "fig1.dat").string(), dat.str());
  std::ostringstream b;
  b << "set multiplot layout 1,2\nset size ratio -1\nset xrange [0:" << p.Lx << "]\nset yrange [-1:60]\n"
    << "set xlabel 'x / d'\nset ylabel 'z / d'\nset style fill solid 0.6 border lc 'black'\n"
    << "set title '(a) initial, {/Symbol f}^i = " << fmt(p.phi_i, "%g") << " (lower portion)'\n"
    << "plot 'fig1.dat' index 0 using 1:2:3 with circles lc rgb '#4a90d9' notitle, "
       "'' index 1 using 1:2:3 with circles lc rgb 'black' notitle\n"
    << "set title " << quote("(c) final, static, job " + job.substr(0, 8)) << "\n"
    << "plot 'fig1.dat' index 2 using 1:2:3 with circles lc rgb '#d9a04a' notitle, "
       "'' index 3 using 1:2:3 with circles lc rgb 'black' notitle\nunset multiplot";
  write_and_plot(cx.opt, "fig1", b.str(), "900,1000");
  return true;
}

}  // namespace granstudy::figures
