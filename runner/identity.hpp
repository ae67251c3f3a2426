// Job identity: a hash of the canonical, normalized parameters with defaults
// filled in. Parameters pass through SimParams, so key order, 1 vs 1.0 and
// omitted defaults do not matter; a start file enters by its content hash,
// not its path.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "engine/params.hpp"

namespace granstudy::runner {

nlohmann::json canonical_params(const SimParams& p);
std::string job_identity(const SimParams& p);

}  // namespace granstudy::runner
