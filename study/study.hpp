// Study files (studies/*.json) and their expansion into jobs.
//
//   params: base parameters (any engine key, the names of `simulate --set`)
//   grid:   {key: [values...]}, a Cartesian product over the keys
//   cases:  optional list of linked parameter sets, crossed with the grid
// A job is one complete parameter set; its identity is a hash of its
// canonical parameters (identity.hpp), so grids that share jobs share work.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/params.hpp"

namespace granstudy::study {

// A bad study: the file, where in it, the value, and why.
struct StudyError : std::runtime_error {
  StudyError(const std::string& file, const std::string& where, const std::string& value, const std::string& why);
};

struct Job {
  std::string id;          // identity hash, 16 hex digits
  SimParams params;
  nlohmann::json varying;      // the grid and case keys that tell this job from the study's others, for display
};

struct Study {
  std::string file, name, title;
  // The study file's estimate of its CPU hours (from measured job costs), 0
  // when it states none; `slurm submit` shares it over the shards.
  double estimated_cpu_hours = 0;
  nlohmann::json spec;     // the file's JSON
  std::vector<Job> jobs;   // in expansion order, duplicates removed
  // Grid and case keys every job holds with one value (left out of `varying`):
  // a job that joins the study later is told apart by them too.
  nlohmann::json fixed = nlohmann::json::object();
};

inline constexpr std::size_t kMaxJobsPerStudy = 100000;

Study load_study(const std::string& path);
// A study file's text (`file` names it in errors; start files are relative to base_dir).
Study study_from_text(const std::string& text, const std::string& file, const std::string& base_dir);
// The spec is an ordered_json so that grid axes expand in file order (last axis fastest).
Study parse_study(const nlohmann::ordered_json& spec, const std::string& file, const std::string& base_dir);

}  // namespace granstudy::study
