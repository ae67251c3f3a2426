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
  std::string study;  // draw from this study instead of the figure's own (fig2, fig7, fig9, accuracy)
  std::FILE* out = stdout;
};

// Draw one figure (fig1 ... fig9, accuracy). Returns 0 drawn, 1 nothing to draw (no done jobs yet).
int draw(const std::string& name, const FigureOptions& opt);
// Draw every figure whose jobs are all done; name the others and what they miss.
int draw_all(const FigureOptions& opt);

// The embedded SQL of a figure's query.
std::string query_text(const std::string& name);

}  // namespace granstudy::figures
