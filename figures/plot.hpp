// What every figure's drawing shares (figures/README.md): a query's result as
// a table, the files it writes (CSV, gnuplot data, the gnuplot script, fits;
// each written whole to a temporary and renamed: common/files.hpp), series and
// their plot commands, and the context a figure is drawn in. Internal to
// figures/.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/database.hpp"
#include "figures/figures.hpp"

namespace granstudy::figures {

namespace fs = std::filesystem;

// A query's result: numbers where SQLite has them, and the text of every cell.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::optional<double>>> num;
  std::vector<std::vector<std::string>> text;
  std::size_t col(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == name) return c;
    throw std::runtime_error("query has no column " + name);
  }
  double at(std::size_t r, const std::string& name) const {
    const auto& v = num[r][col(name)];
    return v ? *v : std::numeric_limits<double>::quiet_NaN();
  }
  std::string str(std::size_t r, const std::string& name) const { return text[r][col(name)]; }
  std::size_t rows() const { return num.size(); }
};

// Runs a figure's SQL with :study bound, and :second_study (the other study a figure
// reads, or the study itself when there is none).
Table run_query(db::Database& d, const std::string& sql, const std::string& study, const std::string& second_study);

struct Series {
  std::string title;
  std::vector<std::array<double, 3>> pts;  // x, y, y error (NaN: none)
  double key = NAN;                        // the grouping value (group())
  std::string colour;                      // gnuplot colour spec ("": gnuplot's cycle)
};

void write_csv(const fs::path& path, const Table& t);
void write_dat(const fs::path& path, const std::vector<Series>& series);
std::string fmt(double x, const char* f = "%.4g");
std::string quote(const std::string& s);
// A gnuplot script drawing the same body to PNG and to SVG, run.
// `made_by`: the command the script's first line names (default `granstudy figure NAME`).
void write_and_plot(const FigureOptions& opt, const std::string& name, const std::string& body,
                    const std::string& size = "900,650", const std::string& made_by = "");
// Plot commands for every series of a .dat file.
std::string plot_series(const std::string& dat, const std::vector<Series>& series, const std::string& with,
                        bool errors);
// Group rows by a key column into series of (x, y, yerr).
std::vector<Series> group(const Table& t, const std::string& key, const std::string& x, const std::string& y,
                          const std::string& yerr, const std::function<std::string(double)>& title,
                          const std::function<bool(std::size_t)>& keep = {});
std::string mu_title(double mu);
// "N = 5000 in 10 d × 10 d, 2–4 seeds a point", from a table's columns
// grains, box_x, box_y and seeds (every figure's caption states its scale).
std::string scale_caption(const Table& t);
// "2–4 seeds a point" alone.
std::string seeds_caption(const Table& t);
// "N = 5000 in 10 d × 10 d, {/Symbol f}^i = 0.13", from columns grains, box_x,
// box_y, phi_i and, where a row's jobs differ, phi_i_max (a figure whose
// series state their own seeds, or with scale_caption's seeds beside it).
std::string pile_caption(const Table& t);
// A stiffness as the paper writes it, in gnuplot's enhanced text: "2·10^{5}", "6.3·10^{7}".
std::string kn_label(double kn);
// One colour per friction coefficient, the same in every figure (Okabe-Ito,
// told apart by colour-blind readers; black for the frictionless series).
std::string mu_colour(double mu);
// Colour each series by its key as a friction coefficient.
void colour_by_mu(std::vector<Series>& series);

struct Context {
  db::Database& db;
  const FigureOptions& opt;
  fs::path dir;
  std::string study;  // bound to :study in the queries
  std::string second_study;   // bound to :second_study: the other study the figure needs ("": none)
  std::string beside;         // the study drawn lighter beside the figure's own (--beside; "": none)
  nlohmann::json fits = nlohmann::json::object();
};

// The figure's query run and its result written as NAME.csv.
Table query_to_csv(Context& cx, const std::string& name);
// The same query on the --beside study, written as NAME-beside.csv; no rows when there is none.
Table beside_to_csv(Context& cx, const std::string& name);
// The beside study's series: titled with its scale first, each in a pale tint
// of its colour (a series without one: gnuplot's default colour `index + 1`).
void make_beside(std::vector<Series>& series, const std::string& scale);
// Plot commands for them: thin, dashed, hollow points (the figure's own: plot_series).
// `first_index`: the .dat index of series[0] (a panel that draws only some of them).
std::string plot_beside(const std::string& dat, const std::vector<Series>& series, const std::string& with,
                        bool errors, std::size_t first_index = 0);
// gnuplot's default colour `lc index + 1`, as "rgb '#RRGGBB'".
std::string default_colour(std::size_t index);
// "k_n = 2·10^{5}, {/Symbol f}^i = 0.13" from a table's kn, kn_max, phi_i and
// phi_i_max columns (a range where the jobs differ): the caption says the jobs' own.
std::string grains_caption(const Table& t);
// "N = 5000 in 10 d × 10 d" (a legend's name for a scale).
std::string pile_label(const Table& t);
// "; lighter: N = 5000 in 10 d × 10 d, 4 seeds a point" for a caption ("" when nothing is beside).
std::string beside_caption(const Table& beside);
// NAME.fits.json, when the figure fitted anything.
void save_fits(Context& cx, const std::string& name);

// The figures, by family (each returns false when there is nothing to draw).
bool fig1(Context& cx);                  // pile.cpp
bool fig9(Context& cx);                  // pile.cpp
bool fig2(Context& cx);                  // packing.cpp
bool fig3(Context& cx);                  // packing.cpp
bool fig4(Context& cx);                  // packing.cpp
bool fig5(Context& cx);                  // packing.cpp
bool fig8(Context& cx);                  // packing.cpp
bool fig6(Context& cx);                  // hard_sphere.cpp
bool fig7(Context& cx);                  // hard_sphere.cpp
bool accuracy(Context& cx);              // accuracy.cpp

}  // namespace granstudy::figures
