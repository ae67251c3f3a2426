// Job identity: a hash of the canonical, normalized parameters with defaults
// filled in. Parameters pass through SimParams, so key order, 1 vs 1.0 and
// omitted defaults do not matter; a start file enters by its content hash,
// not its path.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/params.hpp"

namespace granstudy::study {

// The definition: every key's value, a few left out (identity.cpp says which).
nlohmann::json canonical_params(const SimParams& p);
// canonical_params(p).dump(), byte for byte, written faster (no object built).
std::string canonical_text(const SimParams& p);
// fnv1a64 of canonical_text, 16 hex digits.
std::string job_identity(const SimParams& p);

}  // namespace granstudy::study
