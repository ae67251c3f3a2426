// "Did you mean …?": the name nearest to a mistyped word (the parameters of
// the study files and the command line, commands, options, studies, views).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace granstudy::common {

// Levenshtein distance, case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);
// The name of `names` nearest to `word` by edit distance, if near enough to be
// a typo of it (at most about a third of its letters); empty otherwise.
std::string closest_name(std::string_view word, const std::vector<std::string_view>& names);

}  // namespace granstudy::common
