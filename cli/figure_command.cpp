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
    if (a.flag("help")) {
      std::puts("usage: granstudy figure NAME|all [--db FILE] [--out DIR] [--studies DIR] [--study NAME]\n\n"
                "Regenerates a figure of the paper from the database: NAME.csv (the query's result),\n"
                "NAME.png and NAME.svg (gnuplot; NAME.gp is the script), NAME.fits.json where there are\n"
                "fits. Names: fig1 ... fig9, accuracy. `all` draws every figure whose jobs are all done\n"
                "and names the studies the others are missing. --out defaults to figures-out, --studies\n"
                "(where the study files are, to know which jobs a figure needs) to studies. --study draws\n"
                "from that study's jobs alone (figure 6 reads fig2 and fig7 without it), e.g. --study quick.");
      return 0;
    }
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
