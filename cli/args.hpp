// A small argument reader for the subcommands: "--name VALUE", "--name=VALUE",
// flags, repeated options, positionals. Errors name the argument.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace granstudy::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  Args(int argc, char** argv, int first);
  // Options taking a value; each call consumes all occurrences.
  std::vector<std::string> values(const std::string& name);
  std::string value(const std::string& name, const std::string& fallback = {});
  bool has_value(const std::string& name) const;  // (does not mark the option as known)
  bool flag(const std::string& name);
  std::vector<std::string> positionals();
  // Throw for anything not consumed.
  void finish() const;

 private:
  struct Item { std::string name, value; bool has_value = false; bool used = false; bool from_next = false; };
  std::vector<Item> items_;
  std::vector<std::string> known_;  // every option name asked for: the "did you mean" candidates
};

// An option's value as a number >= lo, or as a whole number >= lo (<= 1e6);
// UsageError naming the option and value otherwise.
double option_number(const std::string& opt, const std::string& v, double lo);
int option_int(const std::string& opt, const std::string& v, int lo);
// A count that may be large (steps, seeds): a whole number, lo <= x <= 10^18.
std::int64_t option_count(const std::string& opt, const std::string& v, std::int64_t lo);

}  // namespace granstudy::cli
