#include "runner/sbatch_options.hpp"

#include <algorithm>
#include <cctype>
#include <optional>
#include <string_view>

namespace granstudy::runner {

namespace {

enum class Arg { none, required, optional };

struct LongOption {
  std::string_view name;
  Arg arg;
};

// sbatch's long options (Slurm 22.05, `man sbatch`) and whether each takes a value.
constexpr LongOption kLong[] = {
    {"account", Arg::required}, {"acctg-freq", Arg::required}, {"array", Arg::required},
    {"batch", Arg::required}, {"bb", Arg::required}, {"bbf", Arg::required}, {"begin", Arg::required},
    {"chdir", Arg::required}, {"cluster-constraint", Arg::required}, {"clusters", Arg::required},
    {"comment", Arg::required}, {"constraint", Arg::required}, {"container", Arg::required},
    {"contiguous", Arg::none}, {"core-spec", Arg::required}, {"cores-per-socket", Arg::required},
    {"cpu-freq", Arg::required}, {"cpus-per-gpu", Arg::required}, {"cpus-per-task", Arg::required},
    {"deadline", Arg::required}, {"delay-boot", Arg::required}, {"dependency", Arg::required},
    {"distribution", Arg::required}, {"error", Arg::required}, {"exclude", Arg::required},
    {"exclusive", Arg::optional}, {"export", Arg::required}, {"export-file", Arg::required},
    {"extra-node-info", Arg::required}, {"get-user-env", Arg::optional}, {"gid", Arg::required},
    {"gpu-bind", Arg::required}, {"gpu-freq", Arg::required}, {"gpus", Arg::required},
    {"gpus-per-node", Arg::required}, {"gpus-per-socket", Arg::required}, {"gpus-per-task", Arg::required},
    {"gres", Arg::required}, {"gres-flags", Arg::required}, {"help", Arg::none}, {"hint", Arg::required},
    {"hold", Arg::none}, {"ignore-pbs", Arg::none}, {"input", Arg::required}, {"job-name", Arg::required},
    {"kill-on-invalid-dep", Arg::required}, {"licenses", Arg::required}, {"mail-type", Arg::required},
    {"mail-user", Arg::required}, {"mcs-label", Arg::required}, {"mem", Arg::required},
    {"mem-bind", Arg::required}, {"mem-per-cpu", Arg::required}, {"mem-per-gpu", Arg::required},
    {"mincpus", Arg::required}, {"network", Arg::required}, {"nice", Arg::optional}, {"no-kill", Arg::optional},
    {"no-requeue", Arg::none}, {"nodefile", Arg::required}, {"nodelist", Arg::required}, {"nodes", Arg::required},
    {"ntasks", Arg::required}, {"ntasks-per-core", Arg::required}, {"ntasks-per-gpu", Arg::required},
    {"ntasks-per-node", Arg::required}, {"ntasks-per-socket", Arg::required}, {"open-mode", Arg::required},
    {"output", Arg::required}, {"overcommit", Arg::none}, {"oversubscribe", Arg::none}, {"parsable", Arg::none},
    {"partition", Arg::required}, {"power", Arg::required}, {"prefer", Arg::required},
    {"priority", Arg::required}, {"profile", Arg::required}, {"propagate", Arg::optional}, {"qos", Arg::required},
    {"quiet", Arg::none}, {"reboot", Arg::none}, {"requeue", Arg::none}, {"reservation", Arg::required},
    {"signal", Arg::required}, {"sockets-per-node", Arg::required}, {"spread-job", Arg::none},
    {"switches", Arg::required}, {"test-only", Arg::none}, {"thread-spec", Arg::required},
    {"threads-per-core", Arg::required}, {"time", Arg::required}, {"time-min", Arg::required},
    {"tmp", Arg::required}, {"uid", Arg::required}, {"usage", Arg::none}, {"use-min-nodes", Arg::none},
    {"verbose", Arg::none}, {"version", Arg::none}, {"wait", Arg::none}, {"wait-all-nodes", Arg::required},
    {"wckey", Arg::required}, {"wrap", Arg::required}};

struct ShortOption {
  char letter;
  std::string_view long_name;
  Arg arg;
};

// sbatch's short options and the long option each stands for.
constexpr ShortOption kShort[] = {
    {'A', "account", Arg::required},     {'B', "extra-node-info", Arg::required}, {'C', "constraint", Arg::required},
    {'D', "chdir", Arg::required},       {'F', "nodefile", Arg::required},        {'G', "gpus", Arg::required},
    {'H', "hold", Arg::none},            {'J', "job-name", Arg::required},        {'L', "licenses", Arg::required},
    {'M', "clusters", Arg::required},    {'N', "nodes", Arg::required},           {'O', "overcommit", Arg::none},
    {'Q', "quiet", Arg::none},           {'S', "core-spec", Arg::required},       {'V', "version", Arg::none},
    {'W', "wait", Arg::none},            {'a', "array", Arg::required},           {'b', "begin", Arg::required},
    {'c', "cpus-per-task", Arg::required}, {'d', "dependency", Arg::required},    {'e', "error", Arg::required},
    {'h', "help", Arg::none},            {'i', "input", Arg::required},           {'k', "no-kill", Arg::optional},
    {'m', "distribution", Arg::required}, {'n', "ntasks", Arg::required},         {'o', "output", Arg::required},
    {'p', "partition", Arg::required},   {'q', "qos", Arg::required},             {'s', "oversubscribe", Arg::none},
    {'t', "time", Arg::required},        {'v', "verbose", Arg::none},             {'w', "nodelist", Arg::required},
    {'x', "exclude", Arg::required}};

[[noreturn]] void refuse(const std::string& line, const std::string& why) {
  throw BatchValueError("sbatch option '" + line + "': " + why);
}

// getopt_long's rule: an exact name wins, else the one option the prefix starts.
std::optional<LongOption> resolve_long(const std::string& line, const std::string& name) {
  std::vector<LongOption> starts;
  for (const LongOption& o : kLong) {
    if (o.name == name) return o;
    if (o.name.substr(0, name.size()) == name) starts.push_back(o);
  }
  if (starts.size() == 1) return starts[0];
  if (starts.size() > 1) {
    std::string all;
    for (const auto& o : starts) all += (all.empty() ? "--" : ", --") + std::string(o.name);
    refuse(line, "--" + name + " is ambiguous to sbatch (" + all + ")");
  }
  return std::nullopt;
}

}  // namespace

void check_batch_value(const std::string& what, const std::string& value) {
  for (char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      throw BatchValueError(what + " '" + value + "': " +
                            (c == '\n' || c == '\r' ? "holds a line break" : "holds a control character") +
                            ", which the batch script cannot hold (it would end the #SBATCH line)");
  }
}

std::string sbatch_word(const std::string& value) {
  std::string w = "\"";
  for (char c : value) {
    if (c == '"' || c == '\\') w += '\\';
    w += c;
  }
  return w + "\"";
}

std::vector<std::string> sbatch_words(const std::string& line) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false, escaped = false;
  char quote = '\0';
  for (char c : line) {
    if (escaped) {
      word += c;
      escaped = false;
    } else if (c == '\\') {
      escaped = in_word = true;
    } else if (quote != '\0') {
      if (c == quote) quote = '\0';
      else word += c;
    } else if (c == '"' || c == '\'') {
      quote = c;
      in_word = true;
    } else if (std::isspace(static_cast<unsigned char>(c))) {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
    } else {
      word += c;
      in_word = true;
    }
  }
  if (quote != '\0') throw BatchValueError("sbatch option '" + line + "': a quote is not closed");
  if (in_word) words.push_back(word);
  return words;
}

std::vector<std::string> sbatch_options_set(const std::string& line) {
  const std::vector<std::string> words = sbatch_words(line);
  std::vector<std::string> set;
  for (std::size_t k = 0; k < words.size(); ++k) {
    const std::string& w = words[k];
    const bool has_next = k + 1 < words.size();
    if (w.size() > 2 && w.compare(0, 2, "--") == 0) {
      const auto eq = w.find('=');
      const std::string name = w.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
      const auto known = resolve_long(line, name);
      set.emplace_back(known ? std::string(known->name) : name);
      if (known && known->arg == Arg::required && eq == std::string::npos) {
        if (!has_next) refuse(line, "--" + std::string(known->name) + " needs a value");
        ++k;  // the next word is its value
      }
      // An option this table lacks (a later Slurm's): a word after it that is no option is its value.
      if (!known && eq == std::string::npos && has_next && words[k + 1].rfind('-', 0) != 0) ++k;
      if (known && known->arg == Arg::none && eq != std::string::npos)
        refuse(line, "--" + std::string(known->name) + " takes no value");
    } else if (w.size() > 1 && w[0] == '-' && w[1] != '-') {
      // -X, -Xvalue, -X value, and flags clustered (-vQ, -Qa 0-3).
      for (std::size_t i = 1; i < w.size(); ++i) {
        const auto s = std::find_if(std::begin(kShort), std::end(kShort), [&](const auto& o) { return o.letter == w[i]; });
        if (s == std::end(kShort)) refuse(line, std::string("sbatch has no option -") + w[i]);
        set.emplace_back(s->long_name);
        if (s->arg == Arg::none) continue;
        const bool attached = i + 1 < w.size();
        if (s->arg == Arg::required && !attached) {
          if (!has_next) refuse(line, std::string("-") + w[i] + " needs a value");
          ++k;
        }
        break;  // the rest of the word, if any, is the value
      }
    } else {
      refuse(line, "'" + w + "' is no option (an sbatch option starts with '-', e.g. --sbatch-arg=--constraint=avx512)");
    }
  }
  return set;
}

const std::vector<std::string>& options_granstudy_writes() {
  static const std::vector<std::string> own = {"array", "signal", "output", "open-mode", "requeue", "no-requeue",
                                               "cpus-per-task", "time", "partition", "job-name", "ntasks"};
  return own;
}

void check_sbatch_arg(const std::string& line) {
  check_batch_value("sbatch option", line);
  if (sbatch_words(line).empty()) refuse(line, "empty (an sbatch option starts with '-')");
  const auto& own = options_granstudy_writes();
  for (const std::string& name : sbatch_options_set(line))
    if (std::find(own.begin(), own.end(), name) != own.end())
      refuse(line, "sets --" + name + ", which granstudy writes itself" +
                       (name == "time" || name == "partition" || name == "cpus-per-task"
                            ? " (give it as slurm submit --" + name + ")"
                            : " (see slurm submit --help)"));
}

}  // namespace granstudy::runner
