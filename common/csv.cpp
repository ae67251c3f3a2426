#include "common/csv.hpp"

namespace granstudy::common {

std::string csv_field(const std::string& s, char sep) {
  if (s.find_first_of(std::string(1, sep) + "\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_line(const std::vector<std::string>& fields, char sep) {
  std::string out;
  for (std::size_t c = 0; c < fields.size(); ++c) {
    if (c) out += sep;
    out += csv_field(fields[c], sep);
  }
  out += '\n';
  return out;
}

}  // namespace granstudy::common
