// `granstudy plot`: a job's history (KE against time) and a user's own study
// (a result against a parameter, a series per value of another), drawn as
// the paper's figures are (figures/plot.hpp): CSV, PNG, SVG and the script.
#include <algorithm>
#include "common/names.hpp"
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "common/csv.hpp"
#include "common/files.hpp"
#include "common/text.hpp"
#include "db/store.hpp"
#include "db/stored_values.hpp"
#include "engine/params.hpp"
#include "figures/plot.hpp"

namespace granstudy::figures {

namespace {

// The directory and the name an --out path stands for ("out/ke" -> out, ke).
FigureOptions options_for(const std::string& out, const std::string& gnuplot, std::string& name) {
  const fs::path p(out);
  FigureOptions fo;
  fo.out_dir = p.has_parent_path() ? p.parent_path().string() : ".";
  fo.gnuplot = gnuplot;
  name = p.filename().string();
  for (const char* ext : {".png", ".svg", ".csv"})
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ext) == 0) name.resize(name.size() - 4);
  if (name.empty()) throw std::invalid_argument("--out " + out + ": names no file");
  // The name is written into the gnuplot script, whose strings are one line:
  // a line break (any control character) cannot be said there.
  if (std::any_of(name.begin(), name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    throw std::invalid_argument("--out: the file name '" + name +
                                "' holds a line break or another control character, which a gnuplot script cannot "
                                "name; the directory may hold one, the name may not");
  fs::create_directories(fo.out_dir);
  return fo;
}

// A default output name from a job id or a study name as a database holds it:
// letters, digits, '-', '_' and '.' kept, anything else (a '/', a quote) '_'.
std::string file_name_part(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return out == "." || out == ".." ? std::string(out.size(), '_') : out;
}

std::string resolve_job(db::Database& d, const std::string& prefix) {
  const auto ids = db::jobs_with_prefix(d, prefix);
  if (ids.empty()) throw std::invalid_argument("no job " + prefix + " in the database");
  if (ids.size() > 1)
    throw std::invalid_argument("job prefix " + prefix + " is ambiguous: " + std::to_string(ids.size()) + " jobs match");
  return ids[0];
}

}  // namespace

int plot_history(const HistoryPlotOptions& opt) {
  db::Database d(opt.db_path, db::OpenMode::read_only);
  const std::string job = resolve_job(d, opt.job);
  const auto rows = db::job_history(d, job);
  if (rows.empty()) {
    std::fprintf(opt.out, "job %s has no history yet (a job of schema 2, or not yet checkpointed)\n", job.c_str());
    return 1;
  }
  db::Stmt st = d.prepare("SELECT params_json, state FROM jobs WHERE job_id = ?1");
  st.bind(1, job);
  st.step();
  const SimParams p = params_from_json(db::stored_params(st.text(0), job));
  const std::string state = st.text(1);
  std::string name;
  const FigureOptions fo = options_for(opt.out_path.empty() ? "history-" + file_name_part(job.substr(0, 8)) : opt.out_path, opt.gnuplot, name);
  const fs::path dir(fo.out_dir);

  std::string csv = common::csv_line(
      {"step", "time", "ke_per_grain", "rotational_share", "contacts_per_grain", "neighbor_builds"});
  std::ostringstream dat;
  dat.precision(17);
  for (const Thermo& t : rows) {
    csv += common::csv_line({std::to_string(t.step), fmt(t.time, "%.17g"), fmt(t.ke_per_grain, "%.17g"),
                             fmt(t.rotational_share, "%.17g"), fmt(t.contacts_per_grain, "%.17g"),
                             std::to_string(t.neighbor_builds)});
    if (t.ke_per_grain > 0)
      dat << t.time << " " << t.ke_per_grain << " " << t.contacts_per_grain << " " << t.rotational_share << "\n";
  }
  common::write_atomically((dir / (name + ".csv")).string(), csv);
  common::write_atomically((dir / (name + ".dat")).string(), dat.str());

  const double t_end = rows.back().time;
  std::ostringstream gp;
  gp << "set title " << quote("job " + job + " (" + state + "): mu = " + fmt(p.mu, "%g") + ", eps = " +
                              fmt(p.eps, "%g") + ", k_n = " + fmt(p.kn, "%g") + ", N = " + std::to_string(p.N) +
                              ", seed " + std::to_string(p.seed))
     << "\n";
  gp << "set xlabel 'time (d/g)^{1/2}'\nset ylabel 'kinetic energy per grain (mgd)'\nset logscale y\n"
        "set format y '10^{%L}'\nset key outside bottom center vertical\nset grid\n"
        "set y2label 'contacts per grain; rotational share of the KE'\nset y2tics\nset y2range [0:*]\n";
  // The stall window: the stretch before the end in which the KE must fall
  // below 0.9 x its lowest, or the job ends as stalled (docs/model.md "Stopping").
  if (p.stall_time > 0 && p.stall_time < t_end)
    gp << "set object 1 rect from " << fmt(t_end - p.stall_time, "%.10g") << ", graph 0 to " << fmt(t_end, "%.10g")
       << ", graph 1 fc rgb '#f4d8a8' fs solid 0.4 noborder behind\n"
       << "set label 1 " << quote("stall window (" + fmt(p.stall_time, "%g") + ")") << " at "
       << fmt(t_end - p.stall_time, "%.10g") << ", graph 0.95 offset 0.5,0 font ',9'\n";
  gp << "plot " << quote(name + ".dat") << " using 1:2 with lines lw 2 lc rgb '#1f4e99' title 'KE per grain', \\\n"
     << "     " << fmt(p.ke_stop, "%.10g") << " with lines dt 2 lw 2 lc rgb '#b22222' title "
     << quote("ke_stop = " + fmt(p.ke_stop, "%g")) << " noenhanced, \\\n"
     << "     " << quote(name + ".dat")
     << " using 1:3 axes x1y2 with lines lw 1 lc rgb '#888888' title 'contacts per grain (touching pairs, bed included, "
        "per grain: about z/2; right axis)', \\\n"
     << "     " << quote(name + ".dat")
     << " using 1:4 axes x1y2 with lines lw 1 dt 3 lc rgb '#2e8b57' title 'rotational share of the KE (0-1; right axis)'\n";
  write_and_plot(fo, name, gp.str(), "900,650", "granstudy plot " + job);
  std::fprintf(opt.out, "wrote %s/%s.{csv,png,svg} (%zu history rows to step %lld)\n", fo.out_dir.c_str(),
               name.c_str(), rows.size(), static_cast<long long>(rows.back().step));
  return 0;
}

namespace {

// The result columns `plot --study` may draw: the view's, less the parameters.
std::vector<std::string> result_columns(db::Database& d) {
  std::vector<std::string> out;
  db::Stmt st = d.prepare("SELECT name FROM pragma_table_info('results') WHERE name <> 'job_id'");
  while (st.step()) out.push_back(st.text(0));
  return out;
}

// The names a physicist types for the result columns (z, phi): the column.
std::string result_alias(const std::string& name) {
  const std::pair<const char*, const char*> aliases[] = {
      {"z", "coordination_number"}, {"phi", "phi_final"}, {"phi_f", "phi_final"}, {"sliding", "sliding_fraction"}};
  for (const auto& [alias, column] : aliases)
    if (name == alias) return column;
  return name;
}

// An axis label: the paper's symbol and unit where it has one, else the name.
std::string axis_label(const std::string& name) {
  const std::pair<const char*, const char*> labels[] = {
      {"mu", "friction coefficient μ"},      {"eps", "restitution ε"},
      {"kn", "k_n (mg/d)"},                    {"phi_i", "initial packing fraction φⁱ"},
      {"coordination_number", "coordination number z"}, {"phi_final", "packing fraction φᶠ"},
      {"init_ke", "initial KE per grain (mgd)"}, {"N", "grains N"},
      {"sliding_fraction", "share of sliding contacts"}, {"surface_height", "surface height (d)"},
      {"mean_overlap", "mean overlap (d)"},    {"max_overlap", "largest overlap (d)"}};
  for (const auto& [key, label] : labels)
    if (name == key) return label;
  return name;
}

std::string choose(const std::string& what, const std::string& given, const std::vector<std::string>& names) {
  if (std::find(names.begin(), names.end(), given) != names.end()) return given;
  std::vector<std::string_view> views(names.begin(), names.end());
  const std::string near = common::closest_name(given, views);
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  throw std::invalid_argument(what + " " + given + ": not one of " + all +
                              (near.empty() ? "" : " (did you mean " + near + "?)"));
}

}  // namespace

// The study as the database holds it: a file of an older schema has no
// study_results view, a name it does not hold is said with the nearest one.
void require_study(db::Database& d, const StudyPlotOptions& opt) {
  {
    db::Stmt view = d.prepare("SELECT count(*) FROM sqlite_master WHERE type = 'view' AND name = 'study_results'");
    view.step();
    if (view.int64(0) == 0) {
      db::Stmt v = d.prepare("PRAGMA user_version");
      v.step();
      throw std::invalid_argument(opt.db_path + " was written by an older granstudy (schema " +
                                  std::to_string(v.int64(0)) + ") and has no study_results view: `granstudy merge " +
                                  opt.db_path + " --into NEW.db` writes an upgraded copy to plot from");
    }
  }
  db::require_study(d, opt.study);
}

int plot_study(const StudyPlotOptions& opt) {
  db::Database d(opt.db_path, db::OpenMode::read_only);
  require_study(d, opt);
  if (const auto bad = db::leave_out_unreadable(d); !bad.empty())
    std::fprintf(opt.out, "%s left out: their results cannot be read:\n%s",
                 common::count_of(bad.size(), "done job").c_str(), db::describe(bad).c_str());
  std::vector<std::string> keys;
  for (const auto& info : param_table())
    if (info.type != "string") keys.emplace_back(info.name);  // numbers to draw against
  const std::string x = choose("--x", opt.x, keys);
  const std::string by = opt.by.empty() ? "" : choose("--by", opt.by, keys);
  const std::string y = choose("--y", result_alias(opt.y), result_columns(d));
  if (!by.empty() && by == x) throw std::invalid_argument("--by " + by + " is the x axis too");
  // Every done job of the study; the rest of its parameters must agree within
  // a point, but for the seed: a point is a mean over seeds.
  const std::string col_x = x == "gamma_n" ? "gamma_n_given" : x, col_by = by == "gamma_n" ? "gamma_n_given" : by;
  db::Stmt st = d.prepare("SELECT v." + col_x + ", " + (by.empty() ? std::string("0") : "v." + col_by) + ", v." + y +
                      ", j.params_json, j.job_id FROM study_results v JOIN jobs j USING (job_id) "
                      "WHERE v.study = ?1 AND v.state = 'done' ORDER BY 1, 2");
  st.bind(1, opt.study);
  struct Point {
    std::vector<double> y;
    std::string rest;  // the parameters but x, by and seed, as JSON
  };
  std::map<std::pair<double, double>, Point> points;
  std::size_t jobs = 0;
  while (st.step()) {
    if (st.is_null(0) || st.is_null(2)) continue;
    // Compared as the report compares them: a key added since a job ran is its default.
    nlohmann::json rest = db::canonical_params(st.text(3), st.text(4));
    for (const std::string& k : {x, by, std::string("seed")})
      if (!k.empty()) rest.erase(k);
    Point& pt = points[{st.real(0), st.is_null(1) ? 0.0 : st.real(1)}];
    const std::string r = rest.dump();
    if (!pt.rest.empty() && pt.rest != r) {
      nlohmann::json a = nlohmann::json::parse(pt.rest), b = rest;
      std::string differ;
      for (auto& [k, v] : a.items())
        if (b.value(k, nlohmann::json()) != v) differ = k;
      for (auto& [k, v] : b.items())
        if (differ.empty() && a.value(k, nlohmann::json()) != v) differ = k;
      throw std::invalid_argument("study " + opt.study + ": the jobs at " + x + " = " + fmt(st.real(0), "%g") +
                                  " differ in " + differ + " too: add --by " + differ +
                                  " (a point is a mean over seeds only)");
    }
    pt.rest = r;
    pt.y.push_back(st.real(2));
    ++jobs;
  }
  if (jobs == 0) {
    std::fprintf(opt.out, "study %s has no done jobs in %s: nothing to plot\n", opt.study.c_str(),
                 opt.db_path.c_str());
    return 1;
  }
  std::string name;
  const FigureOptions fo = options_for(opt.out_path.empty() ? file_name_part(opt.study + "-" + y + "-" + x) : opt.out_path, opt.gnuplot, name);
  std::string csv = common::csv_line({x, by.empty() ? "series" : by, y + "_mean", y + "_stderr", "seeds"});
  std::map<double, Series> series;
  for (const auto& [key, pt] : points) {
    const double n = static_cast<double>(pt.y.size());
    double mean = 0, var = 0;
    for (double v : pt.y) mean += v / n;
    for (double v : pt.y) var += (v - mean) * (v - mean);
    const double err = pt.y.size() > 1 ? std::sqrt(var / (n - 1) / n) : NAN;
    csv += common::csv_line({fmt(key.first, "%.17g"), by.empty() ? "" : fmt(key.second, "%.17g"),
                             fmt(mean, "%.17g"), std::isfinite(err) ? fmt(err, "%.17g") : "",
                             std::to_string(pt.y.size())});
    Series& s = series[key.second];
    s.title = by.empty() ? y : by + " = " + fmt(key.second, "%g");
    s.pts.push_back({key.first, mean, err});
  }
  std::vector<Series> list;
  for (auto& [k, s] : series) list.push_back(std::move(s));
  const fs::path dir(fo.out_dir);
  common::write_atomically((dir / (name + ".csv")).string(), csv);
  write_dat(dir / (name + ".dat"), list);
  std::ostringstream gp;
  gp << "set title " << quote("study " + opt.study + ": " + axis_label(y) + " against " + axis_label(x) +
                              " (mean ± standard error over seeds)")
     << "\nset termoption noenhanced\nset xlabel " << quote(axis_label(x)) << "\nset ylabel " << quote(axis_label(y))
     // The axes span the data (and 3-5 % more), not gnuplot's next round tic.
     << "\nset key top right\nset grid\nset autoscale fix\nset offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  gp << "plot " << plot_series(name + ".dat", list, "yerrorlines", true) << "\n";
  write_and_plot(fo, name, gp.str(), "900,650",
                 "granstudy plot --study " + opt.study + " --x " + x + " --y " + y + (by.empty() ? "" : " --by " + by));
  std::fprintf(opt.out, "wrote %s/%s.{csv,png,svg}: %zu points from %s\n", fo.out_dir.c_str(), name.c_str(),
               points.size(), jobs == 1 ? "1 job" : (std::to_string(jobs) + " jobs").c_str());
  return 0;
}

}  // namespace granstudy::figures
