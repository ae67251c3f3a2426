#include "cli/args.hpp"

#include <string_view>
#include "common/names.hpp"

#include "engine/params.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace granstudy::cli {

namespace {
// "--name" or "--name=value" with a name of letters, digits, '-' and '_': an SQL
// string that starts with a "-- comment" line is a positional, not an option.
bool is_option(const std::string& a) {
  if (a.size() < 3 || a.rfind("--", 0) != 0) return false;
  const std::string name = a.substr(2, a.find('=') - 2);
  if (name.empty()) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_')) return false;
  return true;
}
}  // namespace

Args::Args(int argc, char** argv, int first) {
  bool options_end = false;  // after a bare "--" every token is a positional
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (!options_end && a == "--") {
      options_end = true;
    } else if (!options_end && is_option(a)) {
      Item it;
      auto eq = a.find('=');
      if (eq != std::string::npos) {
        it.name = a.substr(2, eq - 2);
        it.value = a.substr(eq + 1);
        it.has_value = true;
      } else {
        it.name = a.substr(2);
        // A following token that is not an option is this option's value; flags
        // are resolved when asked for (see flag()).
        if (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) {  // "--x" or "-- SQL": not a value
          it.value = argv[++i];
          it.has_value = true;
          it.from_next = true;
        }
      }
      items_.push_back(it);
    } else {
      items_.push_back({"", a, true, false, false});
    }
  }
}

std::vector<std::string> Args::values(const std::string& name) {
  known_.push_back(name);
  std::vector<std::string> out;
  for (auto& it : items_)
    if (!it.used && it.name == name) {
      if (!it.has_value) throw UsageError("option --" + name + " needs a value");
      it.used = true;
      out.push_back(it.value);
    }
  return out;
}

std::string Args::value(const std::string& name, const std::string& fallback) {
  auto v = values(name);
  if (v.empty()) return fallback;
  if (v.size() > 1) throw UsageError("option --" + name + " given more than once");
  return v.front();
}

bool Args::has_value(const std::string& name) const {
  for (const auto& it : items_)
    if (!it.used && it.name == name) return true;
  return false;
}

bool Args::flag(const std::string& name) {
  known_.push_back(name);
  bool found = false;
  for (std::size_t k = 0; k < items_.size(); ++k) {
    auto& it = items_[k];
    if (it.used || it.name != name) continue;
    it.used = true;
    found = true;
    // A flag has no value: give a token we took as its value back as a positional.
    if (it.has_value && it.from_next) {
      items_.insert(items_.begin() + static_cast<std::ptrdiff_t>(k) + 1, Item{"", it.value, true, false, false});
      it.has_value = false;
      it.from_next = false;
    }
  }
  return found;
}

std::vector<std::string> Args::positionals() {
  std::vector<std::string> out;
  for (auto& it : items_)
    if (!it.used && it.name.empty()) {
      it.used = true;
      out.push_back(it.value);
    }
  return out;
}

void Args::finish() const {
  for (const auto& it : items_)
    if (!it.used) {
      if (it.name.empty()) throw UsageError("unexpected argument '" + it.value + "'");
      std::vector<std::string_view> names(known_.begin(), known_.end());
      const std::string near = common::closest_name(it.name, names);
      throw UsageError("unknown option --" + it.name + (near.empty() ? "" : " (did you mean --" + near + "?)"));
    }
}

double option_number(const std::string& opt, const std::string& v, double lo) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !std::isfinite(x) || x < lo)
    throw UsageError("option --" + opt + " = " + v + ": expected a number >= " + std::to_string(lo));
  return x;
}

int option_int(const std::string& opt, const std::string& v, int lo) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < lo || x > 1000000)
    throw UsageError("option --" + opt + " = " + v + ": expected a whole number >= " + std::to_string(lo));
  return static_cast<int>(x);
}

std::int64_t option_count(const std::string& opt, const std::string& v, std::int64_t lo) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || errno == ERANGE || x < lo || x > 1'000'000'000'000'000'000LL)
    throw UsageError("option --" + opt + " = " + v + ": expected a whole number >= " + std::to_string(lo));
  return static_cast<std::int64_t>(x);
}

}  // namespace granstudy::cli
