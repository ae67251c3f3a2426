// granstudy: a thin driver over the libraries; the commands are cli/commands.cpp's list.
#include <cstdio>
#include "common/names.hpp"
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "engine/params.hpp"

namespace {

using granstudy::cli::commands;
using granstudy::cli::find_command;

// A suggestion is a command that starts with what was typed, or one a typo
// away; never a guess at a command that deletes (gc, forget) from a word
// that is not nearly its name.
int unknown_command(const std::string& cmd) {
  if (cmd.empty()) {
    std::fprintf(stderr, "granstudy: error: an empty command name (try granstudy --help)\n");
    return 2;
  }
  std::vector<std::string_view> names;
  std::string starting;
  for (const auto& c : commands()) {
    names.push_back(c.name);
    if (std::string_view(c.name).substr(0, cmd.size()) == cmd) starting += (starting.empty() ? "" : ", ") + std::string(c.name);
  }
  std::string near = granstudy::common::closest_name(cmd, names);
  // A short word, or a command that deletes: only one letter off.
  const bool deletes = near == "gc" || near == "forget";
  if (!near.empty() && (cmd.size() < 3 || deletes) && granstudy::common::edit_distance(cmd, near) > 1) near.clear();
  if (!starting.empty() && starting.find(',') != std::string::npos)
    std::fprintf(stderr, "granstudy: error: unknown command '%s' (did you mean one of %s?)\n", cmd.c_str(),
                 starting.c_str());
  else if (!starting.empty() || !near.empty())
    std::fprintf(stderr, "granstudy: error: unknown command '%s' (did you mean %s?)\n", cmd.c_str(),
                 (starting.empty() ? near : starting).c_str());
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
  if (what == "help") {  // `help help`: what help does
    granstudy::cli::print_usage(stdout);
    return 0;
  }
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
