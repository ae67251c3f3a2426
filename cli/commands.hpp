// The granstudy subcommands. Each returns the process exit status:
// 0 success, 1 a run that did not converge or failed, 2 bad input.
#pragma once

namespace granstudy::cli {

int cmd_simulate(int argc, char** argv);
int cmd_scene(int argc, char** argv);
int cmd_params(int argc, char** argv);
int cmd_measure(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_status(int argc, char** argv);
int cmd_query(int argc, char** argv);
int cmd_export(int argc, char** argv);
int cmd_figure(int argc, char** argv);
int cmd_slurm(int argc, char** argv);
int cmd_merge(int argc, char** argv);

}  // namespace granstudy::cli
