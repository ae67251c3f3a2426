#include "study/study.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <set>
#include <unordered_set>
#include <sstream>

#include "common/files.hpp"
#include "common/json_input.hpp"
#include "study/identity.hpp"

namespace granstudy::study {

namespace fs = std::filesystem;
using ordered = nlohmann::ordered_json;

StudyError::StudyError(const std::string& file, const std::string& where, const std::string& value,
                       const std::string& why)
    : std::runtime_error(file + ": " + where + (value.empty() ? "" : " = " + value) + ": " + why) {}

namespace {

std::string short_value(const ordered& v) {
  std::string s = v.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// A study file's value of `key` as the engine takes it (a start file's path
// made absolute), set on p: throws StudyError naming where it stands.
nlohmann::json apply(SimParams& p, const std::string& file, const std::string& where, const std::string& key,
                     const ordered& value, const std::string& base_dir) {
  nlohmann::json v(value);
  if (key == "start" && v.is_string() && !v.get<std::string>().empty()) {
    fs::path sp(v.get<std::string>());
    if (sp.is_relative()) sp = fs::path(base_dir) / sp;
    if (!fs::exists(sp)) throw StudyError(file, where, short_value(value), "start file " + sp.string() + " does not exist");
    if (const std::string kind = common::not_regular_file_kind(sp.string()); !kind.empty())
      throw StudyError(file, where, short_value(value), "start file " + sp.string() + " is " + kind + ", not a regular file");
    v = fs::weakly_canonical(sp).string();
  }
  try {
    set_param_json(p, key, v);
  } catch (const ParamError& e) {
    throw StudyError(file, where, short_value(value), e.why);
  }
  return v;
}

using Axes = std::vector<std::pair<std::string, std::vector<nlohmann::json>>>;
using Case = std::vector<std::pair<std::string, nlohmann::json>>;

// The keys a study has, its name (a file-name-safe word), title, description.
void read_header(Study& st, const ordered& spec, const std::string& file) {
  if (!spec.is_object()) throw StudyError(file, "top level", "", "a study is a JSON object");
  const std::set<std::string> allowed = {"name", "title", "description", "estimated_cpu_hours", "params", "grid", "cases"};
  for (const auto& [k, v] : spec.items())
    if (!allowed.count(k))
      throw StudyError(file, k, short_value(v),
                       "unknown key (a study has name, title, description, estimated_cpu_hours, params, grid, cases)");
  if (!spec.contains("name") || !spec["name"].is_string() || spec["name"].get<std::string>().empty())
    throw StudyError(file, "name", spec.contains("name") ? short_value(spec["name"]) : "", "a non-empty string is required");
  st.name = spec["name"].get<std::string>();
  for (char c : st.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      throw StudyError(file, "name", short_value(spec["name"]), "use letters, digits, '_', '-' and '.' only");
  if (spec.contains("title")) {
    if (!spec["title"].is_string()) throw StudyError(file, "title", short_value(spec["title"]), "must be a string");
    st.title = spec["title"].get<std::string>();
  }
  if (spec.contains("description") && !spec["description"].is_string())
    throw StudyError(file, "description", short_value(spec["description"]), "must be a string");
  if (spec.contains("estimated_cpu_hours")) {
    const auto& e = spec["estimated_cpu_hours"];
    if (!e.is_number() || !(e.get<double>() > 0) || !std::isfinite(e.get<double>()))
      throw StudyError(file, "estimated_cpu_hours", short_value(e),
                       "a number of CPU hours > 0 (the study's cost estimated from measured job costs)");
    st.estimated_cpu_hours = e.get<double>();
  }
}

void check_job_count(std::size_t total, const std::string& file, const std::string& where) {
  if (total > kMaxJobsPerStudy)
    throw StudyError(file, where, "", "more than " + std::to_string(kMaxJobsPerStudy) + " jobs: split the study");
}

// Grid axes, in file order; each value as the engine takes it, converted and
// checked once, not per job.
Axes read_grid(const ordered& spec, const SimParams& base, const std::string& file, const std::string& base_dir,
               std::size_t& total) {
  Axes axes;
  if (!spec.contains("grid")) return axes;
  if (!spec["grid"].is_object()) throw StudyError(file, "grid", short_value(spec["grid"]), "must be an object");
  for (const auto& [k, v] : spec["grid"].items()) {
    if (!is_param_key(k)) throw StudyError(file, "grid." + k, "", unknown_parameter_why(k));
    if (!v.is_array()) throw StudyError(file, "grid." + k, short_value(v), "a grid axis is a list of values");
    if (v.empty()) throw StudyError(file, "grid." + k, "[]", "empty grid axis: the study would have no jobs");
    std::vector<nlohmann::json> vals;
    SimParams probe = base;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string at = "grid." + k + "[" + std::to_string(i) + "]";
      nlohmann::json value = apply(probe, file, at, k, v[i], base_dir);
      // [1, 1, 1.0] would be the same jobs three times: refused, not collapsed.
      for (std::size_t j = 0; j < vals.size(); ++j)
        if (vals[j] == value)
          throw StudyError(file, at, short_value(v[i]),
                           "the same value as grid." + k + "[" + std::to_string(j) + "]: each value once, please");
      vals.push_back(std::move(value));
    }
    total *= vals.size();
    check_job_count(total, file, "grid");
    axes.emplace_back(k, std::move(vals));
  }
  return axes;
}

// The linked parameter sets, each checked alone; one empty case without them.
std::vector<Case> read_cases(const ordered& spec, const SimParams& base, const Axes& axes, const std::string& file,
                             const std::string& base_dir, std::size_t& total) {
  if (!spec.contains("cases")) return {Case{}};
  const auto& c = spec["cases"];
  if (!c.is_array()) throw StudyError(file, "cases", short_value(c), "must be a list of parameter objects");
  if (c.empty()) throw StudyError(file, "cases", "[]", "empty cases list: the study would have no jobs");
  std::vector<Case> cases;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const std::string at = "cases[" + std::to_string(i) + "]";
    if (!c[i].is_object()) throw StudyError(file, at, short_value(c[i]), "must be an object");
    Case one;
    for (const auto& [k, v] : c[i].items()) {
      for (const auto& ax : axes)
        if (ax.first == k) throw StudyError(file, at + "." + k, short_value(v), "key is also a grid axis");
      SimParams probe = base;
      one.emplace_back(k, apply(probe, file, at + "." + k, k, v, base_dir));
    }
    cases.push_back(std::move(one));
  }
  total *= cases.size();
  check_job_count(total, file, "cases");
  return cases;
}

// One job: the base, one grid point and one case, checked together.
Job make_job(const SimParams& base, const Axes& axes, const std::vector<std::size_t>& idx, const Case& one,
             const std::string& file) {
  Job job;
  job.params = base;
  job.varying = nlohmann::json::object();
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const auto& v = axes[a].second[idx[a]];
    set_param_json(job.params, axes[a].first, v);
    job.varying[axes[a].first] = v;
  }
  for (const auto& [k, v] : one) {
    set_param_json(job.params, k, v);
    job.varying[k] = v;
  }
  try {
    validate(job.params);
    validate_budget(job.params);
  } catch (const ParamError& e) {
    std::string where = "job";
    for (const auto& [k, v] : job.varying.items()) where += " " + k + "=" + v.dump();
    throw StudyError(file, where + " (" + e.key + ")", e.value, e.why);
  }
  job.id = job_identity(job.params);
  return job;
}

// The next grid point (an odometer, last axis fastest); false after the last.
bool next_point(std::vector<std::size_t>& idx, const Axes& axes) {
  for (std::size_t a = axes.size(); a > 0; --a) {
    if (++idx[a - 1] < axes[a - 1].second.size()) return true;
    idx[a - 1] = 0;
  }
  return false;
}

// A key every job holds with one value says nothing about a job (cases that
// spell out every parameter): only the keys that tell the jobs apart stay in
// `varying`, what a job is called in listings and messages.
// (Compared as parameter values: a case that leaves a key out has its default.)
void drop_constant_keys(std::vector<Job>& jobs, nlohmann::json& fixed) {
  if (jobs.size() < 2) return;
  std::set<std::string> keys;
  for (const Job& j : jobs)
    for (const auto& [k, v] : j.varying.items()) keys.insert(k);
  std::vector<nlohmann::json> values;
  values.reserve(jobs.size());
  for (const Job& j : jobs) values.push_back(params_to_json(j.params));
  for (const std::string& k : keys) {
    const bool same = std::all_of(values.begin() + 1, values.end(),
                                  [&](const nlohmann::json& v) { return v.value(k, nlohmann::json()) == values.front().value(k, nlohmann::json()); });
    if (!same) continue;
    fixed[k] = values.front().value(k, nlohmann::json());
    for (Job& j : jobs) j.varying.erase(k);
  }
}

}  // namespace

Study parse_study(const ordered& spec, const std::string& file, const std::string& base_dir) {
  Study st;
  st.file = file;
  st.spec = nlohmann::json::parse(spec.dump());
  read_header(st, spec, file);
  SimParams base;
  if (spec.contains("params")) {
    if (!spec["params"].is_object()) throw StudyError(file, "params", short_value(spec["params"]), "must be an object");
    for (const auto& [k, v] : spec["params"].items()) apply(base, file, "params." + k, k, v, base_dir);
  }
  std::size_t total = 1;
  const Axes axes = read_grid(spec, base, file, base_dir, total);
  const std::vector<Case> cases = read_cases(spec, base, axes, file, base_dir, total);
  // Cases outermost, then the grid in file order; a job met twice is kept once.
  std::unordered_set<std::string> seen;
  seen.reserve(total);
  for (const Case& one : cases) {
    std::vector<std::size_t> idx(axes.size(), 0);
    do {
      Job job = make_job(base, axes, idx, one, file);
      if (seen.insert(job.id).second) st.jobs.push_back(std::move(job));
    } while (next_point(idx, axes));
  }
  drop_constant_keys(st.jobs, st.fixed);
  return st;
}

Study load_study(const std::string& path) {
  if (const std::string kind = common::not_regular_file_kind(path); !kind.empty())
    throw StudyError(path, "file", "", "the study file is " + kind + ", not a regular file");
  std::ifstream in(path);
  if (!in) throw StudyError(path, "file", "", "cannot open study file");
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string base_dir = fs::path(path).has_parent_path() ? fs::path(path).parent_path().string() : ".";
  return study_from_text(buf.str(), path, base_dir);
}

Study study_from_text(const std::string& text, const std::string& file, const std::string& base_dir) {
  ordered spec;
  try {
    spec = common::parse_json_input(text);
  } catch (const common::JsonInputError& e) {
    throw StudyError(file, e.where, "", e.why);
  }
  return parse_study(spec, file, base_dir);
}

}  // namespace granstudy::study
