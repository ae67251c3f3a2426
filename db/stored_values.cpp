#include "db/stored_values.hpp"

#include <set>

#include "common/json_input.hpp"
#include "engine/params.hpp"

namespace granstudy::db {

nlohmann::json stored_params(const std::string& params_json, const std::string& job_id) {
  const auto refuse = [&](const std::string& why) {
    throw StoredValueError("job " + job_id + ": its stored parameters (params_json) " + why);
  };
  if (params_json.size() > kMaxStoredParamsBytes)
    refuse("are " + std::to_string(params_json.size()) + " bytes, more than the " +
           std::to_string(kMaxStoredParamsBytes) + " a job's parameters may take");
  nlohmann::json j;
  try {
    j = nlohmann::json(common::parse_json_input(params_json));
  } catch (const common::JsonInputError& e) {
    refuse(std::string("are not readable: ") + e.what());
  }
  if (!j.is_object()) refuse("are not a JSON object");
  return j;
}

nlohmann::json canonical_params(const std::string& params_json, const std::string& job_id) {
  const nlohmann::json stored = stored_params(params_json, job_id);
  SimParams p;
  try {
    for (const auto& [k, v] : stored.items())
      if (!v.is_null()) set_param_json(p, k, v);
  } catch (const std::exception& e) {
    throw StoredValueError("job " + job_id + ": its stored parameters are not valid: " + e.what());
  }
  return params_to_json(p);
}

namespace {

// Each result a claim or a figure reads, with the range it must lie in. A
// value that SQLite holds as text or a blob is no number; NaN is stored as
// NULL, ±inf fails every range.
struct Range {
  const char* column;
  const char* inside;  // an SQL condition on the value, true when it can be read
  const char* range;   // the same, said
};
constexpr Range kRanges[] = {
    {"coordination_number", "v >= 0 AND v <= 12", "[0, 12]"},
    {"phi_final", "v > 0 AND v < 1", "(0, 1)"},
    {"surface_height", "v > -1e300 AND v < 1e300", "a finite height"},
    {"sliding_fraction", "v >= 0 AND v <= 1", "[0, 1]"},
    {"box_x", "v > 0 AND v < 1e300", "a positive finite length"},
    {"box_y", "v > 0 AND v < 1e300", "a positive finite length"},
    {"n_mobile", "v >= 1", "at least 1 grain"},
    {"n_bulk", "v >= 0", "0 or more grains"},
    {"steps", "v >= 0 AND v < 1e18", "0 or more steps"},
    {"dt", "v > 0 AND v < 1e300", "a positive finite time step"},
    {"mean_overlap", "v >= 0 AND v < 1", "[0, 1) d"},
    {"max_overlap", "v >= 0 AND v < 1", "[0, 1) d"},
};

// `condition` with each word "v" replaced by `column`.
std::string on_column(const std::string& condition, const std::string& column) {
  std::string out;
  for (std::size_t i = 0; i < condition.size(); ++i) {
    const bool word = condition[i] == 'v' && (i == 0 || condition[i - 1] == ' ') &&
                      (i + 1 == condition.size() || condition[i + 1] == ' ');
    out += word ? column : std::string(1, condition[i]);
  }
  return out;
}

// One row per problem: the job, the column, the value as text, its type, the range.
std::string check_sql() {
  std::string sql;
  for (const Range& r : kRanges) {
    if (!sql.empty()) sql += " UNION ALL ";
    const std::string c = std::string("r.") + r.column;
    sql += "SELECT j.job_id, '" + std::string(r.column) + "', CAST(" + c + " AS TEXT), typeof(" + c + "), '" +
           r.range + "' FROM jobs j JOIN results r USING (job_id) WHERE j.state = 'done' AND (typeof(" + c +
           ") NOT IN ('integer', 'real') OR NOT (" + on_column(r.inside, c) + "))";
  }
  return sql;
}

}  // namespace

std::vector<UnreadableResult> unreadable_results(Database& d) {
  std::vector<UnreadableResult> out;
  std::set<std::string> named;
  const auto add = [&](const std::string& id, const std::string& why) {
    if (named.insert(id).second) out.push_back({id, why});
  };
  Stmt st = d.prepare(check_sql() + " ORDER BY 1");
  while (st.step()) {
    const std::string type = st.text(3);
    // (Built by appends: GCC 12 warns falsely on "literal" + string here.)
    std::string value = type == "null" ? "NULL" : st.text(2);
    if (type == "text") {
      value.insert(value.begin(), '\'');
      value.push_back('\'');
    }
    add(st.text(0), st.text(1) + " = " + value +
                        (type == "integer" || type == "real" ? ", outside " + st.text(4) : ", not a number"));
  }
  Stmt dist = d.prepare(
      "SELECT DISTINCT x.job_id, x.kind, typeof(x.value) FROM distributions x JOIN jobs j USING (job_id) "
      "WHERE j.state = 'done' AND (typeof(x.value) NOT IN ('integer', 'real') OR x.value > 1e300 OR x.value < -1e300 "
      "OR typeof(x.lo) NOT IN ('integer', 'real') OR typeof(x.hi) NOT IN ('integer', 'real')) ORDER BY 1");
  while (dist.step()) add(dist.text(0), "a bin of its " + dist.text(1) + " distribution is not a finite number");
  return out;
}

std::vector<UnreadableResult> leave_out_unreadable(Database& d) {
  std::vector<UnreadableResult> bad = unreadable_results(d);
  if (bad.empty()) return bad;
  d.exec("CREATE TEMP TABLE IF NOT EXISTS unreadable_job(job_id TEXT PRIMARY KEY)");
  Stmt add = d.prepare("INSERT OR IGNORE INTO temp.unreadable_job(job_id) VALUES (?1)");
  for (const auto& u : bad) {
    add.reset();
    add.bind(1, u.job_id).run();
  }
  // Unqualified names look in the temp schema first: every query that names
  // these reads the views.
  for (const char* name : {"results", "distributions", "study_results"})
    d.exec(std::string("CREATE TEMP VIEW IF NOT EXISTS ") + name + " AS SELECT * FROM main." + name +
           " WHERE job_id NOT IN (SELECT job_id FROM temp.unreadable_job)");
  return bad;
}

std::string describe(const std::vector<UnreadableResult>& bad) {
  std::string s;
  for (std::size_t k = 0; k < bad.size() && k < 10; ++k) s += "  job " + bad[k].job_id + ": " + bad[k].why + "\n";
  if (bad.size() > 10) s += "  and " + std::to_string(bad.size() - 10) + " more\n";
  return s;
}

}  // namespace granstudy::db
