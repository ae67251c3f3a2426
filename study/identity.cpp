#include "study/identity.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "engine/hash.hpp"

namespace granstudy::study {

namespace {
// A start file enters by its content: fnv1a64 of its bytes.
std::string start_file_hash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes.str())));
  return std::string("fnv1a64:") + hex;
}
}  // namespace

// The keys each parameter's row keeps (IdentityRule, engine/params.cpp): with
// a start file not the scene's, with gamma_n given not eps, a key added after
// the first schema only off its default.
nlohmann::json canonical_params(const SimParams& p) {
  nlohmann::json j = nlohmann::json::object();
  for_each_identity_value(p, [&](std::string_view k, const nlohmann::json& v) { j[std::string(k)] = v; });
  if (!p.start.empty()) j["start"] = start_file_hash(p.start);
  return j;  // nlohmann::json objects keep keys sorted: the dump is canonical
}

std::string canonical_text(const SimParams& p) {
  // canonical_params(p).dump(), written without building the object: the
  // keys in std::map order (bytewise), each value as nlohmann dumps it
  // (test: Identity.CanonicalTextIsTheDump).
  if (!p.start.empty()) return canonical_params(p).dump();  // rare: hashes the file anyway
  std::vector<std::pair<std::string_view, nlohmann::json>> kv;
  kv.reserve(32);
  for_each_identity_value(p, [&](std::string_view k, const nlohmann::json& v) { kv.emplace_back(k, v); });
  std::sort(kv.begin(), kv.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string text = "{";
  text.reserve(512);
  // One serializer for every value: the one basic_json::dump makes for each.
  nlohmann::detail::serializer<nlohmann::json> out(nlohmann::detail::output_adapter<char, std::string>(text), ' ');
  for (const auto& [k, v] : kv) {
    if (text.size() > 1) text += ',';
    text += '"';
    text += k;  // parameter names are plain identifiers: nothing to escape
    text += "\":";
    out.dump(v, false, false, 0);
  }
  text += '}';
  return text;
}

std::string job_identity(const SimParams& p) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(canonical_text(p))));
  return hex;
}

}  // namespace granstudy::study
