// A user's JSON file (a study, a manifest), read strictly: nesting capped
// before anything parses it (a file of 100 000 brackets must not exhaust the
// stack of whatever walks it), duplicate keys refused (JSON leaves them
// undefined; silently keeping the last hides a typo), and every error placed
// at its line and column.
#pragma once

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace granstudy::common {

inline constexpr int kMaxJsonDepth = 64;

struct JsonInputError : std::runtime_error {
  JsonInputError(std::string where_, std::string why_);
  std::string where;  // "line 3, column 17", or "grid" for a duplicate key
  std::string why;
};

// Throws JsonInputError.
nlohmann::ordered_json parse_json_input(const std::string& text);

}  // namespace granstudy::common
