// granstudy figure: a figure of the paper from the database (figures/).
#include <cstdio>
#include <exception>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "figures/figures.hpp"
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

}  // namespace granstudy::cli
