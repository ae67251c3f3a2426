// Values read back from a results database are input, as a study file is: a
// file from a colleague may hold anything. Parameters (params_json) are read
// with the study file's caps (nesting, size); a done job's results must be
// numbers inside the range the physics allows (a coordination number in
// [0, 12], a packing fraction in (0, 1), …) or the job is named and no
// verdict or plotted point is drawn from it.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "db/database.hpp"

namespace granstudy::db {

inline constexpr std::size_t kMaxStoredParamsBytes = 64 * 1024;  // a job's parameters are ~1 kB

struct StoredValueError : DbError {
  using DbError::DbError;
};

// A job's stored parameters, parsed; throws StoredValueError naming the job
// (deeper than common::kMaxJsonDepth, longer than kMaxStoredParamsBytes, not
// JSON, not an object).
nlohmann::json stored_params(const std::string& params_json, const std::string& job_id);

// The same through today's parameter table (engine/params.hpp), as every
// reader compares jobs: a key added since the job ran reads as its default,
// a null as the default it stands for. Throws StoredValueError naming the
// job for a key or a value the table refuses.
nlohmann::json canonical_params(const std::string& params_json, const std::string& job_id);

// A done job whose results cannot be read as a measurement, and why (the
// first problem found: "coordination_number = 1e+308, outside [0, 12]").
struct UnreadableResult {
  std::string job_id;
  std::string why;
};

// Every done job of `d` whose results row is missing a value the figures and
// the claims read, holds one that is no finite number, or one out of its
// range; its distributions are checked too (every bin's value a finite number).
std::vector<UnreadableResult> unreadable_results(Database& d);

// The unreadable jobs of `d`, and from here on this connection's `results`,
// `distributions` and `study_results` leave them out (TEMP views over the
// main ones: the file is not written). For the figures and `plot --study`,
// which say what was left out.
std::vector<UnreadableResult> leave_out_unreadable(Database& d);

// The text of one line per unreadable job, "job J: WHY", ten then a count.
std::string describe(const std::vector<UnreadableResult>& bad);

}  // namespace granstudy::db
