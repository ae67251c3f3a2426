// `granstudy report`: one page that judges every claim of the paper from the
// databases (report/claims.cpp), as report.md and a self-contained
// report.html (figures inlined as SVG; no external script, style or font).
// Its output depends only on the databases' done jobs: regenerating it from
// the same files gives the same bytes.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace granstudy::report {

struct ReportOptions {
  std::vector<std::string> db_paths;  // read in order; a job in two files is read once
  std::string out_dir = "granstudy-report";
  std::FILE* out = stdout;            // one line per claim and where the files went
};

// Returns 0 when written (whatever the verdicts).
int write_report(const ReportOptions& opt);

}  // namespace granstudy::report
