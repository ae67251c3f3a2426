#include "report/data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "db/database.hpp"
#include "engine/params.hpp"

namespace granstudy::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_value(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return x == y || std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  }
  return a == b;
}

void read_one(const std::string& path, Data& data, std::map<std::string, std::size_t>& index) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": no such database file");
  db::Database d(path, db::OpenMode::read_only);
  db::Stmt st = d.prepare(
      "SELECT j.job_id, j.params_json, r.coordination_number, r.phi_final, r.surface_height, r.sliding_fraction, "
      "r.box_x, r.box_y, r.n_mobile, r.n_bulk FROM jobs j JOIN results r USING (job_id) "
      "WHERE j.state = 'done' ORDER BY j.job_id");
  std::vector<std::size_t> fresh;  // jobs first read from this file: their distributions come from it
  while (st.step()) {
    const std::string id = st.text(0);
    if (index.count(id)) continue;
    Job j;
    j.job_id = id;
    // Through the parameter table: a key added since the job ran reads as its default.
    SimParams sp;
    const nlohmann::json stored = nlohmann::json::parse(st.text(1));
    for (const auto& [k, v] : stored.items())
      if (!v.is_null()) set_param_json(sp, k, v);
    j.params = params_to_json(sp);
    auto real = [&](int c) { return st.is_null(c) ? kNaN : st.real(c); };
    j.coordination_number = real(2);
    j.phi_final = real(3);
    j.surface_height = real(4);
    j.sliding_fraction = real(5);
    j.box_x = real(6);
    j.box_y = real(7);
    j.n_mobile = static_cast<int>(st.int64(8));
    j.n_bulk = static_cast<int>(st.int64(9));
    index[id] = data.jobs.size();
    fresh.push_back(data.jobs.size());
    data.jobs.push_back(std::move(j));
  }
  db::Stmt s = d.prepare(
      "SELECT sj.job_id, s.name FROM study_jobs sj JOIN studies s USING (study_id) ORDER BY s.name, sj.job_id");
  while (s.step()) {
    const auto it = index.find(s.text(0));
    if (it == index.end()) continue;
    auto& list = data.jobs[it->second].studies;
    if (std::find(list.begin(), list.end(), s.text(1)) == list.end()) list.push_back(s.text(1));
  }
  db::Stmt ds = d.prepare(
      "SELECT job_id, kind, lo, hi, value FROM distributions "
      "WHERE kind IN ('P_z', 'g_r', 'g_near_contact', 'ft_over_fn', 'zeta') ORDER BY job_id, kind, bin");
  std::vector<bool> is_fresh(data.jobs.size(), false);
  for (std::size_t k : fresh) is_fresh[k] = true;
  while (ds.step()) {
    const auto it = index.find(ds.text(0));
    if (it == index.end() || !is_fresh[it->second]) continue;
    data.jobs[it->second].distributions[ds.text(1)].push_back({ds.real(2), ds.real(3), ds.real(4)});
  }
}

}  // namespace

double Job::num(const std::string& key) const {
  const auto it = params.find(key);
  if (it == params.end() || !it->is_number()) return kNaN;
  return it->get<double>();
}

Data load(const std::vector<std::string>& db_paths) {
  Data data;
  std::map<std::string, std::size_t> index;
  for (const auto& p : db_paths) {
    read_one(p, data, index);
    data.sources.push_back(p);
  }
  for (auto& j : data.jobs) std::sort(j.studies.begin(), j.studies.end());
  std::sort(data.jobs.begin(), data.jobs.end(), [](const Job& a, const Job& b) { return a.job_id < b.job_id; });
  return data;
}

std::vector<const Job*> select(const Data& data, const Where& where) {
  std::vector<const Job*> out;
  for (const auto& j : data.jobs) {
    bool ok = true;
    for (auto it = where.begin(); it != where.end() && ok; ++it) {
      const auto p = j.params.find(it.key());
      ok = p != j.params.end() && same_value(*p, it.value());
    }
    if (ok) out.push_back(&j);
  }
  return out;
}

Point point_of(const std::vector<const Job*>& jobs, const std::function<double(const Job&)>& value) {
  // The jobs of a point may differ only by their seed.
  for (const Job* j : jobs)
    for (auto it = j->params.begin(); it != j->params.end(); ++it) {
      if (it.key() == "seed") continue;
      const auto other = jobs.front()->params.find(it.key());
      if (other == jobs.front()->params.end() || !same_value(*other, it.value()))
        throw std::runtime_error("jobs " + jobs.front()->job_id + " and " + j->job_id + " differ in " + it.key() +
                                 ", not only by seed");
    }
  Point p;
  p.jobs = jobs;
  std::sort(p.jobs.begin(), p.jobs.end(), [](const Job* a, const Job* b) { return a->seed() < b->seed(); });
  const double n = static_cast<double>(p.jobs.size());
  double sum = 0, sq = 0;
  for (const Job* j : p.jobs) sum += value(*j);
  p.mean = p.jobs.empty() ? kNaN : sum / n;
  for (const Job* j : p.jobs) sq += (value(*j) - p.mean) * (value(*j) - p.mean);
  p.stderr_ = p.jobs.size() > 1 ? std::sqrt(sq / (n - 1) / n) : kNaN;
  return p;
}

std::map<double, Point> points_by(const std::vector<const Job*>& jobs, const std::string& key,
                                  const std::function<double(const Job&)>& value) {
  std::map<double, std::vector<const Job*>> groups;
  for (const Job* j : jobs) groups[j->num(key)].push_back(j);
  std::map<double, Point> out;
  for (auto& [k, list] : groups) out[k] = point_of(list, value);
  return out;
}

}  // namespace granstudy::report
