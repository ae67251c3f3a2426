// CSV as RFC 4180 writes it: a field holding the separator, a quote or a line
// break is quoted, its quotes doubled. The one CSV writer of granstudy
// (`query --format csv|tsv`, the figures' CSVs).
#pragma once

#include <string>
#include <vector>

namespace granstudy::common {

std::string csv_field(const std::string& s, char sep = ',');
// The fields joined by sep, each quoted as needed, with a trailing newline.
std::string csv_line(const std::vector<std::string>& fields, char sep = ',');

}  // namespace granstudy::common
