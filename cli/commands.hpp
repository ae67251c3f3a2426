// The granstudy commands (commands.cpp holds the one list). Each handler
// returns the process exit status: 0 success, 1 a run that did not converge
// or failed, 2 bad input.
#pragma once

#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace granstudy::cli {

struct Command {
  std::string_view name;
  const char* summary;  // one line: `granstudy --help`, the README's table
  const char* help;     // `granstudy CMD --help`, `granstudy help CMD`: usage lines, a blank line, the rest
  int (*run)(int argc, char** argv);
};

const std::vector<Command>& commands();
const Command* find_command(std::string_view name);

// Print the command's help to stdout; returns 0 (the exit status of --help).
int show_help(std::string_view name);
// Its usage lines on one line, "usage: " taken out.
std::string synopsis(const Command& c);
void print_usage(std::FILE* out);
// The README's command table, as Markdown.
void print_markdown_table(std::FILE* out);

int cmd_simulate(int argc, char** argv);
int cmd_scene(int argc, char** argv);
int cmd_params(int argc, char** argv);
int cmd_measure(int argc, char** argv);
int cmd_run(int argc, char** argv);
int cmd_status(int argc, char** argv);
int cmd_studies(int argc, char** argv);
int cmd_forget(int argc, char** argv);
int cmd_gc(int argc, char** argv);
int cmd_query(int argc, char** argv);
int cmd_export(int argc, char** argv);
int cmd_figure(int argc, char** argv);
int cmd_plot(int argc, char** argv);
int cmd_report(int argc, char** argv);
int cmd_slurm(int argc, char** argv);
int cmd_merge(int argc, char** argv);

}  // namespace granstudy::cli
