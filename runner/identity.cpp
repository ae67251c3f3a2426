#include "runner/identity.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/hash.hpp"

namespace granstudy::runner {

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

std::string job_identity(const SimParams& p) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(fnv1a64(canonical_params(p).dump())));
  return hex;
}

}  // namespace granstudy::runner
