// Words for counts in what granstudy prints: "1 job", "2 jobs".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace granstudy::common {

// n and the noun, plural unless n is 1 (many: the plural when it is not noun + "s").
inline std::string count_of(std::size_t n, std::string_view noun, std::string_view many = {}) {
  std::string out = std::to_string(n) + " ";
  if (n == 1) out += noun;
  else if (!many.empty()) out += many;
  else (out += noun) += 's';
  return out;
}

}  // namespace granstudy::common
