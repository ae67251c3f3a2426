// granstudy: a thin driver over the engine, runner and db libraries.
#include <cstdio>
#include <cstring>
#include <string>

#include "cli/commands.hpp"
#include "engine/params.hpp"

namespace {

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: granstudy COMMAND [options]\n"
               "\n"
               "commands:\n"
               "  run        run a study (a grid of simulations) into the SQLite database, resumably\n"
               "  status     jobs by state, per study\n"
               "  query      run SQL on the database (read-only), as csv, tsv, json or a table\n"
               "  export     a job's final configuration as a LAMMPS dump or CSV\n"
               "  slurm      run a study on a Slurm cluster as a job array: submit, status, resubmit\n"
               "  merge      merge databases (a Slurm array's shard files) into one, by job identity\n"
               "  figure     regenerate a figure of the paper (CSV, PNG, SVG) from the database\n"
               "  simulate   run one pour-and-settle simulation and print its measurements\n"
               "  scene      write the generated start of a simulation as a LAMMPS data file\n"
               "  measure    measure a static packing from a LAMMPS dump or data file (any code's)\n"
               "  params     list every parameter key with its meaning and default\n"
               "\n"
               "granstudy COMMAND --help shows the options of a command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    usage(stdout);
    return 0;
  }
  if (cmd == "--version") {
    std::printf("granstudy %s (%s)\n", GRANSTUDY_VERSION, GRANSTUDY_GIT_REV);
    return 0;
  }
  if (cmd == "simulate") return granstudy::cli::cmd_simulate(argc, argv);
  if (cmd == "scene") return granstudy::cli::cmd_scene(argc, argv);
  if (cmd == "params") return granstudy::cli::cmd_params(argc, argv);
  if (cmd == "measure") return granstudy::cli::cmd_measure(argc, argv);
  if (cmd == "run") return granstudy::cli::cmd_run(argc, argv);
  if (cmd == "status") return granstudy::cli::cmd_status(argc, argv);
  if (cmd == "query") return granstudy::cli::cmd_query(argc, argv);
  if (cmd == "export") return granstudy::cli::cmd_export(argc, argv);
  if (cmd == "figure") return granstudy::cli::cmd_figure(argc, argv);
  if (cmd == "slurm") return granstudy::cli::cmd_slurm(argc, argv);
  if (cmd == "merge") return granstudy::cli::cmd_merge(argc, argv);
  const std::string near = granstudy::closest_name(
      cmd, {"run", "status", "query", "export", "slurm", "merge", "figure", "simulate", "scene", "measure", "params"});
  if (!near.empty())
    std::fprintf(stderr, "granstudy: error: unknown command '%s' (did you mean %s?)\n", cmd.c_str(), near.c_str());
  else
    std::fprintf(stderr, "granstudy: error: unknown command '%s' (try granstudy --help)\n", cmd.c_str());
  return 2;
}
