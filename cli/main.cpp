// granstudy: a thin driver over the libraries; the commands are cli/commands.cpp's list.
#include <cstdio>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/params.hpp"

namespace {

using granstudy::cli::commands;
using granstudy::cli::find_command;

int unknown_command(const std::string& cmd) {
  std::vector<std::string_view> names;
  for (const auto& c : commands()) names.push_back(c.name);
  const std::string near = granstudy::closest_name(cmd, names);
  if (!near.empty())
    std::fprintf(stderr, "granstudy: error: unknown command '%s' (did you mean %s?)\n", cmd.c_str(), near.c_str());
  else
    std::fprintf(stderr, "granstudy: error: unknown command '%s' (try granstudy --help)\n", cmd.c_str());
  return 2;
}

// granstudy help [COMMAND | --markdown]
int help(int argc, char** argv) {
  if (argc < 3) {
    granstudy::cli::print_usage(stdout);
    return 0;
  }
  const std::string what = argv[2];
  if (what == "--markdown") {
    granstudy::cli::print_markdown_table(stdout);
    return 0;
  }
  if (find_command(what)) return granstudy::cli::show_help(what);
  return unknown_command(what);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    granstudy::cli::print_usage(stderr);
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h") {
    granstudy::cli::print_usage(stdout);
    return 0;
  }
  if (cmd == "help") return help(argc, argv);
  if (cmd == "--version") {
    std::printf("granstudy %s (%s)\n", GRANSTUDY_VERSION, GRANSTUDY_GIT_REV);
    return 0;
  }
  if (const auto* c = find_command(cmd)) return c->run(argc, argv);
  return unknown_command(cmd);
}
