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

// Through the parameter table: a key added since the job ran reads as its default.
nlohmann::json canonical_params(const std::string& params_json) {
  SimParams sp;
  const nlohmann::json stored = nlohmann::json::parse(params_json);
  for (const auto& [k, v] : stored.items())
    if (!v.is_null()) set_param_json(sp, k, v);
  return params_to_json(sp);
}

void read_one(const std::string& path, Data& data, std::map<std::string, std::size_t>& index,
              std::map<std::string, std::size_t>& stalled_index) {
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
    j.params = canonical_params(st.text(1));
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
  db::Stmt stalled = d.prepare("SELECT job_id, params_json FROM jobs WHERE state = 'stalled' ORDER BY job_id");
  while (stalled.step()) {
    const std::string id = stalled.text(0);
    if (index.count(id) || stalled_index.count(id)) continue;  // done in an earlier file: done
    stalled_index[id] = data.stalled.size();
    data.stalled.push_back({id, {}, canonical_params(stalled.text(1))});
  }
  db::Stmt s = d.prepare(
      "SELECT sj.job_id, s.name FROM study_jobs sj JOIN studies s USING (study_id) ORDER BY s.name, sj.job_id");
  auto add_study = [](std::vector<std::string>& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  while (s.step()) {
    if (const auto it = index.find(s.text(0)); it != index.end()) add_study(data.jobs[it->second].studies, s.text(1));
    if (const auto it = stalled_index.find(s.text(0)); it != stalled_index.end())
      add_study(data.stalled[it->second].studies, s.text(1));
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

nlohmann::json without_seed(nlohmann::json params) {
  params.erase("seed");
  return params;
}

double Job::num(const std::string& key) const {
  const auto it = params.find(key);
  if (it == params.end() || !it->is_number()) return kNaN;
  return it->get<double>();
}

Data load(const std::vector<std::string>& db_paths) {
  Data data;
  std::map<std::string, std::size_t> index, stalled_index;
  for (const auto& p : db_paths) {
    read_one(p, data, index, stalled_index);
    data.sources.push_back(p);
  }
  // A job stalled in one file and done in a later one is done.
  std::erase_if(data.stalled, [&](const StalledJob& s) { return index.count(s.job_id) > 0; });
  for (auto& j : data.jobs) std::sort(j.studies.begin(), j.studies.end());
  for (auto& s : data.stalled) std::sort(s.studies.begin(), s.studies.end());
  std::sort(data.jobs.begin(), data.jobs.end(), [](const Job& a, const Job& b) { return a.job_id < b.job_id; });
  std::sort(data.stalled.begin(), data.stalled.end(),
            [](const StalledJob& a, const StalledJob& b) { return a.job_id < b.job_id; });
  std::map<std::string, std::vector<int>> stalled_seeds;  // by the parameters without the seed
  for (const auto& s : data.stalled)
    stalled_seeds[without_seed(s.params).dump()].push_back(static_cast<int>(s.params.value("seed", 0.0)));
  for (auto& j : data.jobs) {
    const auto it = stalled_seeds.find(without_seed(j.params).dump());
    if (it == stalled_seeds.end()) continue;
    j.stalled_seeds = it->second;
    std::sort(j.stalled_seeds.begin(), j.stalled_seeds.end());
  }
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
