#include "common/json_input.hpp"

#include <algorithm>
#include <set>
#include <vector>

namespace granstudy::common {

JsonInputError::JsonInputError(std::string where_, std::string why_)
    : std::runtime_error(where_ + ": " + why_), where(std::move(where_)), why(std::move(why_)) {}

namespace {

std::string line_column(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// Refuses nesting deeper than kMaxJsonDepth, by a scan that knows strings.
void check_depth(const std::string& text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw JsonInputError(line_column(text, i),
                             "JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// The text after nlohmann's "parse error at line L, column C: ".
std::string reason(const nlohmann::ordered_json::parse_error& e) {
  const std::string w = e.what();
  const auto colon = w.find(": ", w.find("column"));
  return colon == std::string::npos ? w : w.substr(colon + 2);
}

}  // namespace

nlohmann::ordered_json parse_json_input(const std::string& text) {
  check_depth(text);
  using json = nlohmann::ordered_json;
  // The keys of each open object, and the key path to it, for duplicates.
  std::vector<std::set<std::string>> keys;
  std::vector<std::string> path;
  std::string pending_key;
  const json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys.emplace_back();
        path.push_back(pending_key);
        break;
      case json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        if (!path.empty()) path.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string k = parsed.get<std::string>();
        if (!keys.empty() && !keys.back().insert(k).second) {
          std::string where;
          for (const auto& p : path)
            if (!p.empty()) where += (where.empty() ? "" : ".") + p;
          throw JsonInputError(where.empty() ? "top level" : where, "duplicate key \"" + k + "\"");
        }
        pending_key = k;
        break;
      }
      case json::parse_event_t::array_start: path.push_back(pending_key); break;
      case json::parse_event_t::array_end:
        if (!path.empty()) path.pop_back();
        break;
      default: break;
    }
    return true;
  };
  try {
    return json::parse(text, cb);
  } catch (const json::parse_error& e) {
    throw JsonInputError(line_column(text, e.byte == 0 ? 0 : e.byte - 1), "malformed JSON: " + reason(e));
  } catch (const json::exception& e) {
    // A number too large for a double (1e400) and the like (found by fuzzing).
    throw JsonInputError("JSON", std::string("unreadable JSON: ") + e.what());
  }
}

}  // namespace granstudy::common
