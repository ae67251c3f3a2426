// The report's figures, drawn from the same per-seed rows as the claims
// (report/svg.hpp): the paper's stated values and curves drawn with ours.
#pragma once

#include <string>
#include <vector>

#include "report/data.hpp"

namespace granstudy::report {

struct ReportFigure {
  std::string name;     // file name without .svg
  std::string caption;  // what is drawn, and from which jobs
  std::string svg;
};

// Every figure that has data (a figure without any is left out).
std::vector<ReportFigure> report_figures(const Data& d);

}  // namespace granstudy::report
