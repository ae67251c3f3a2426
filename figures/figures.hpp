// `granstudy figure`: the paper's figures from the database. Each figure is a
// plain SQL query (db/queries/NAME.sql), a CSV of its result, fits where the
// paper has them (fit.hpp), and a gnuplot script drawing PNG and SVG with the
// paper's stated numbers overlaid.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace granstudy::figures {

struct FigureOptions {
  std::string db_path;
  std::string out_dir = "figures-out";
  std::string studies_dir = "studies";
  std::string gnuplot = "gnuplot";
  std::string study;   // draw from this study (or comma list of studies) instead of the figure's own
  std::string beside;  // a second study (or list) drawn lighter beside it (figures 2, 3, 4, 5, 8, 9; "": none)
  std::FILE* out = stdout;
};

// Draw one figure (fig1 ... fig9, accuracy). Returns 0 drawn, 1 nothing to draw (no done jobs yet).
int draw(const std::string& name, const FigureOptions& opt);
// Draw every figure whose jobs are all done; name the others and what they miss.
int draw_all(const FigureOptions& opt);

// `granstudy plot JOB`: a job's history, KE per grain against time (log y),
// with ke_stop and the stall window marked: OUT.csv, OUT.png, OUT.svg.
struct HistoryPlotOptions {
  std::string db_path, job;  // job: its identity or a unique prefix
  std::string out_path;      // without extension; default history-<job>
  std::string gnuplot = "gnuplot";
  std::FILE* out = stdout;
};
int plot_history(const HistoryPlotOptions& opt);

// `granstudy plot --study S --x KEY --y COLUMN [--by KEY]`: a result against a
// parameter over a study's done jobs, one series per value of --by, each
// point the mean ± standard error over seeds (the other parameters must agree
// within a point): OUT.csv, OUT.png, OUT.svg.
struct StudyPlotOptions {
  std::string db_path, study, x, y, by;
  std::string out_path;  // without extension; default <study>-<y>-<x>
  std::string gnuplot = "gnuplot";
  std::FILE* out = stdout;
};
int plot_study(const StudyPlotOptions& opt);

// The embedded SQL of a figure's query.
std::string query_text(const std::string& name);

}  // namespace granstudy::figures
