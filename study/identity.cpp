#include "study/identity.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "engine/hash.hpp"

namespace granstudy::study {

nlohmann::json canonical_params(const SimParams& p) {
  nlohmann::json j = params_to_json(p);
  if (!p.start.empty()) {
    std::ifstream in(p.start, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a64(bytes.str())));
    j["start"] = std::string("fnv1a64:") + hex;
  }
  // With N and the box from the file, the generated-scene keys do not apply.
  if (!p.start.empty()) {
    for (const char* k : {"N", "Lx", "Ly", "phi_i", "init_ke", "bed"}) j.erase(k);
  }
  // gamma_n given wins over eps: eps then has no effect.
  if (p.gamma_n >= 0.0) j.erase("eps");
  // Keys added after the first schema enter the identity only when they differ
  // from their default, so that every job of an older database keeps its
  // identity (and resumes) under a newer granstudy.
  if (p.stall_time == SimParams{}.stall_time) j.erase("stall_time");
  return j;  // nlohmann::json objects keep keys sorted: the dump is canonical
}

std::string canonical_text(const SimParams& p) {
  // canonical_params(p).dump(), written without building the object: the
  // keys in std::map order (bytewise), each value as nlohmann dumps it, the
  // keys canonical_params drops left out (test: Identity.CanonicalTextIsTheDump).
  if (!p.start.empty()) return canonical_params(p).dump();  // rare: hashes the file anyway
  const bool drop_eps = p.gamma_n >= 0.0, drop_stall = p.stall_time == SimParams{}.stall_time;
  std::vector<std::pair<std::string_view, nlohmann::json>> kv;
  kv.reserve(32);
  for_each_param_value(p, [&](std::string_view k, const nlohmann::json& v) {
    if ((drop_eps && k == "eps") || (drop_stall && k == "stall_time")) return;
    kv.emplace_back(k, v);
  });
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
