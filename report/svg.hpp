// A small, dependency-free SVG plotter for the report: points with error
// bars and lines, linear or log axes, the legend under the plot (never on
// the data). Its output depends only on its input, byte for byte, so the
// committed report can be regenerated exactly (no gnuplot version in it).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granstudy::report {

struct SvgSeries {
  std::string name;                          // legend text ("": not in the legend)
  std::vector<std::array<double, 3>> pts;    // x, y, y error (NaN or 0: none)
  bool line = false;                         // a line through the points instead of markers
  bool dashed = false;
  int colour = 0;                            // index into the palette (Okabe-Ito, colour-blind safe)
  int marker = 0;                            // 0 circle, 1 triangle, 2 square, 3 diamond (the paper's symbols)
  bool light = false;                        // drawn at 40 % opacity (another scale beside the headline's)
};

struct SvgPlot {
  std::string title, xlabel, ylabel;
  bool logx = false, logy = false;
  std::optional<std::array<double, 2>> xrange, yrange;
  std::vector<std::pair<double, std::string>> xticks;  // labelled positions instead of automatic ticks
  std::vector<SvgSeries> series;
};

std::string render_svg(const SvgPlot& plot);

// Text for XML or HTML: & < > " escaped.
std::string xml_escape(const std::string& s);

}  // namespace granstudy::report
