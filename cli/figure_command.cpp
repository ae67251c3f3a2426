// granstudy figure: a figure of the paper from the database (figures/);
// granstudy plot: a job's history, or a user's own study.
#include <cstdio>
#include <algorithm>
#include <exception>
#include <filesystem>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "figures/figures.hpp"
#include "report/report.hpp"
#include "db/database.hpp"

namespace granstudy::cli {

int cmd_figure(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("figure");
    figures::FigureOptions opt;
    opt.db_path = a.value("db", db::default_db_path());
    opt.out_dir = a.value("out", opt.out_dir);
    opt.studies_dir = a.value("studies", opt.studies_dir);
    opt.study = a.value("study");
    opt.beside = a.value("beside");
    const auto pos = a.positionals();
    a.finish();
    if (pos.size() != 1) throw UsageError("figure needs one NAME (fig1 ... fig9, accuracy) or all");
    if (pos[0] == "all") return figures::draw_all(opt);
    return figures::draw(pos[0], opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granstudy: error: %s\n", e.what());
    return 2;
  }
}

int cmd_plot(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("plot");
    const std::string db_path = a.value("db", db::default_db_path());
    const std::string out = a.value("out"), study = a.value("study");
    const std::string x = a.value("x"), y = a.value("y"), by = a.value("by");
    const auto pos = a.positionals();
    a.finish();
    if (!study.empty()) {
      if (!pos.empty()) throw UsageError("plot --study draws a study, not a job: no JOB with it");
      if (x.empty() || y.empty()) throw UsageError("plot --study needs --x KEY and --y COLUMN");
      figures::StudyPlotOptions opt;
      opt.db_path = db_path;
      opt.study = study;
      opt.x = x;
      opt.y = y;
      opt.by = by;
      opt.out_path = out;
      return figures::plot_study(opt);
    }
    if (pos.size() != 1) throw UsageError("plot needs one JOB (its identity or a unique prefix), or --study S");
    if (!x.empty() || !y.empty() || !by.empty()) throw UsageError("--x, --y and --by go with --study");
    figures::HistoryPlotOptions opt;
    opt.db_path = db_path;
    opt.job = pos[0];
    opt.out_path = out;
    return figures::plot_history(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granstudy: error: %s\n", e.what());
    return 2;
  }
}

int cmd_report(int argc, char** argv) {
  try {
    Args a(argc, argv, 2);
    if (a.flag("help")) return show_help("report");
    report::ReportOptions opt;
    opt.db_paths = a.values("db");
    opt.out_dir = a.value("out", opt.out_dir);
    const auto pos = a.positionals();
    a.finish();
    if (!pos.empty()) throw UsageError("report takes no positional arguments (databases go with --db FILE)");
    if (opt.db_paths.empty()) {
      // The committed results-only files, in name order.
      const std::filesystem::path dir = "studies/results";
      if (std::filesystem::is_directory(dir))
        for (const auto& e : std::filesystem::directory_iterator(dir))
          if (e.path().extension() == ".db") opt.db_paths.push_back(e.path().string());
      std::sort(opt.db_paths.begin(), opt.db_paths.end());
      if (opt.db_paths.empty()) throw UsageError("no --db FILE given and no studies/results/*.db here");
    }
    return report::write_report(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granstudy: error: %s\n", e.what());
    return 2;
  }
}

}  // namespace granstudy::cli
