#include "report/data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include "db/database.hpp"
#include "db/stored_values.hpp"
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

// Through the parameter table (db::canonical_params), the file named on a refusal.
nlohmann::json canonical_params(const std::string& params_json, const std::string& job_id, const std::string& path) {
  try {
    return db::canonical_params(params_json, job_id);
  } catch (const db::StoredValueError& e) {
    throw DataError(path + ": " + e.what());
  }
}

// The values the report reads of a job, as one comparable row.
std::vector<double> measured(const Job& j) {
  return {j.coordination_number, j.phi_final, j.surface_height, j.sliding_fraction,
          j.box_x,               j.box_y,     static_cast<double>(j.n_mobile), static_cast<double>(j.n_bulk),
          static_cast<double>(j.steps), j.dt, j.mean_overlap, j.max_overlap};
}

bool same_numbers(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(a[k] == b[k]) && !(std::isnan(a[k]) && std::isnan(b[k]))) return false;
  return true;
}

bool same_bins(const std::map<std::string, std::vector<Bin>>& a, const std::map<std::string, std::vector<Bin>>& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [kind, bins] : a) {
    const auto it = b.find(kind);
    if (it == b.end() || it->second.size() != bins.size()) return false;
    for (std::size_t k = 0; k < bins.size(); ++k)
      if (!same_numbers({bins[k].lo, bins[k].hi, bins[k].value},
                        {it->second[k].lo, it->second[k].hi, it->second[k].value}))
        return false;
  }
  return true;
}

[[noreturn]] void disagree(const std::string& id, const std::string& first, const std::string& second,
                           const std::string& what) {
  throw DataError("job " + id + " is done in both " + first + " and " + second + " with different " + what +
                  ": the report reads one measurement per job (merge refuses the same; keep the file you trust, "
                  "or forget the job in the other)");
}

struct Index {
  std::map<std::string, std::size_t> done, stalled, unreadable, not_arrested;
};

void read_one(const std::string& path, Data& data, Index& index) {
  db::require_database_file(path);  // a directory, a FIFO, a link loop: said as such
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error(path + ": no such database file");
  db::Database d(path, db::OpenMode::read_only);
  std::map<std::string, std::string> unreadable;
  for (const auto& u : db::unreadable_results(d)) unreadable[u.job_id] = u.why;
  db::Stmt st = d.prepare(
      "SELECT j.job_id, j.params_json, r.coordination_number, r.phi_final, r.surface_height, r.sliding_fraction, "
      "r.box_x, r.box_y, r.n_mobile, r.n_bulk, coalesce(r.bulk_contacts, 0), r.steps, r.dt, r.mean_overlap, "
      "r.max_overlap, j.state, r.ke_per_grain, r.wall_s FROM jobs j JOIN results r USING (job_id) "
      "WHERE j.state IN ('done', 'did_not_arrest') ORDER BY j.job_id");
  std::vector<std::size_t> fresh;          // jobs first read from this file: their distributions come from it
  std::map<std::string, Job> seen_before;  // jobs an earlier file holds: compared with it
  while (st.step()) {
    const std::string id = st.text(0);
    if (const auto u = unreadable.find(id); u != unreadable.end()) {
      if (index.done.count(id)) disagree(id, data.jobs[index.done[id]].source, path, "results (here " + u->second + ")");
      if (!index.unreadable.count(id)) {
        index.unreadable[id] = data.unreadable.size();
        data.unreadable.push_back({id, path, u->second, canonical_params(st.text(1), id, path)});
      }
      continue;
    }
    if (const auto u = index.unreadable.find(id); u != index.unreadable.end())
      disagree(id, data.unreadable[u->second].source, path, "results (there " + data.unreadable[u->second].why + ")");
    Job j;
    j.job_id = id;
    j.source = path;
    auto real = [&](int c) { return st.is_null(c) ? kNaN : st.real(c); };
    j.coordination_number = real(2);
    j.phi_final = real(3);
    j.surface_height = real(4);
    j.sliding_fraction = real(5);
    j.box_x = real(6);
    j.box_y = real(7);
    j.n_mobile = static_cast<int>(st.int64(8));
    j.n_bulk = static_cast<int>(st.int64(9));
    j.bulk_contacts = st.int64(10);
    j.steps = st.int64(11);
    j.dt = real(12);
    j.mean_overlap = real(13);
    j.max_overlap = real(14);
    j.ke_per_grain = real(16);
    j.wall_s = real(17);
    if (st.text(15) == "did_not_arrest") {  // no packing: kept apart, counted by the arrest claims
      if (!index.not_arrested.count(id)) {
        j.params = canonical_params(st.text(1), id, path);
        index.not_arrested[id] = data.not_arrested.size();
        data.not_arrested.push_back(std::move(j));
      }
      continue;
    }
    if (const auto it = index.done.find(id); it != index.done.end()) {
      if (!same_numbers(measured(data.jobs[it->second]), measured(j)))
        disagree(id, data.jobs[it->second].source, path, "results");
      seen_before.emplace(id, std::move(j));
      continue;
    }
    j.params = canonical_params(st.text(1), id, path);
    index.done[id] = data.jobs.size();
    fresh.push_back(data.jobs.size());
    data.jobs.push_back(std::move(j));
  }
  db::Stmt stalled = d.prepare("SELECT job_id, params_json FROM jobs WHERE state = 'stalled' ORDER BY job_id");
  while (stalled.step()) {
    const std::string id = stalled.text(0);
    if (index.done.count(id) || index.stalled.count(id)) continue;  // done in an earlier file: done
    index.stalled[id] = data.stalled.size();
    data.stalled.push_back({id, {}, canonical_params(stalled.text(1), id, path)});
  }
  db::Stmt s = d.prepare(
      "SELECT sj.job_id, s.name FROM study_jobs sj JOIN studies s USING (study_id) ORDER BY s.name, sj.job_id");
  auto add_study = [](std::vector<std::string>& list, const std::string& name) {
    if (std::find(list.begin(), list.end(), name) == list.end()) list.push_back(name);
  };
  while (s.step()) {
    if (const auto it = index.done.find(s.text(0)); it != index.done.end())
      add_study(data.jobs[it->second].studies, s.text(1));
    if (const auto it = index.stalled.find(s.text(0)); it != index.stalled.end())
      add_study(data.stalled[it->second].studies, s.text(1));
    if (const auto it = index.not_arrested.find(s.text(0)); it != index.not_arrested.end())
      add_study(data.not_arrested[it->second].studies, s.text(1));
  }
  db::Stmt ds = d.prepare(
      "SELECT job_id, kind, lo, hi, value FROM distributions "
      "WHERE kind IN ('P_z', 'g_r', 'g_near_contact', 'ft_over_fn', 'zeta') ORDER BY job_id, kind, bin");
  std::vector<bool> is_fresh(data.jobs.size(), false);
  for (std::size_t k : fresh) is_fresh[k] = true;
  while (ds.step()) {
    const Bin bin{ds.real(2), ds.real(3), ds.real(4)};
    if (const auto again = seen_before.find(ds.text(0)); again != seen_before.end()) {
      again->second.distributions[ds.text(1)].push_back(bin);
      continue;
    }
    const auto it = index.done.find(ds.text(0));
    if (it == index.done.end() || !is_fresh[it->second]) continue;
    data.jobs[it->second].distributions[ds.text(1)].push_back(bin);
  }
  for (const auto& [id, j] : seen_before)
    if (!same_bins(data.jobs[index.done[id]].distributions, j.distributions))
      disagree(id, data.jobs[index.done[id]].source, path, "distributions");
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
  Index index;
  for (const auto& p : db_paths) {
    read_one(p, data, index);
    data.sources.push_back(p);
  }
  // A job stalled in one file and done in a later one is done.
  std::erase_if(data.stalled, [&](const StalledJob& s) { return index.done.count(s.job_id) > 0; });
  std::sort(data.unreadable.begin(), data.unreadable.end(),
            [](const UnreadableJob& a, const UnreadableJob& b) { return a.job_id < b.job_id; });
  for (auto& j : data.jobs) std::sort(j.studies.begin(), j.studies.end());
  for (auto& j : data.not_arrested) std::sort(j.studies.begin(), j.studies.end());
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

namespace {

bool matches(const nlohmann::json& params, const Where& where) {
  for (auto it = where.begin(); it != where.end(); ++it) {
    const auto p = params.find(it.key());
    if (p == params.end() || !same_value(*p, it.value())) return false;
  }
  return true;
}

}  // namespace

std::vector<const Job*> select_readable(const Data& data, const Where& where) {
  std::vector<const Job*> out;
  for (const auto& j : data.jobs)
    if (matches(j.params, where)) out.push_back(&j);
  return out;
}

std::vector<const Job*> select_not_arrested(const Data& data, const Where& where) {
  std::vector<const Job*> out;
  for (const auto& j : data.not_arrested)
    if (matches(j.params, where)) out.push_back(&j);
  return out;
}

std::vector<const Job*> select(const Data& data, const Where& where) {
  for (const auto& u : data.unreadable)
    if (matches(u.params, where))
      throw UnreadableJobSelected("job " + u.job_id + " of " + u.source + ": " + u.why +
                                  ": no verdict is drawn from it (fix or forget the job)");
  for (const auto& p : data.incomplete)
    if (matches(p.params, where)) {
      // Seeds that stalled under a shorter stall rule than the scale's: their continuation decides them.
      std::string waiting;
      for (const auto& s : data.awaiting)
        if (without_seed(s.params) == p.params)
          waiting += (waiting.empty() ? "" : ", ") + std::to_string(static_cast<int>(s.params.value("seed", 0.0)));
      if (!waiting.empty())
        waiting = "; seed" + std::string(waiting.find(',') == std::string::npos ? " " : "s ") + waiting +
                  " stalled under a shorter stall rule than the scale's and wait for a continuation at it "
                  "(docs/reproduction.md rule b: raise their study's stall_time to the scale's, and `granstudy run` continues them "
                  "from where they stalled and keeps its done jobs)";
      throw IncompletePointSelected("the point of job " + p.job_id + " has " + std::to_string(p.counted) + " of its " +
                                    std::to_string(p.planned) + " planned seeds done: no verdict until it has them" +
                                    waiting);
    }
  return select_readable(data, where);
}

Data at_scale(const Data& all, int n, double lx, double ly, double stall_time) {
  const auto here = [&](const nlohmann::json& p) {
    return p.value("N", 0.0) == n && p.value("Lx", 0.0) == lx && p.value("Ly", 0.0) == ly;
  };
  const auto stall_of = [](const nlohmann::json& p) { return p.value("stall_time", 100.0); };
  // Under a shorter stall rule than the scale's (see data.hpp): done carries over, an end by the rule does not.
  const auto shorter = [&](const nlohmann::json& p) { return stall_time > 0 && stall_of(p) > 0 && stall_of(p) < stall_time; };
  const auto at_long = [&](const nlohmann::json& p) { return stall_time > 0 && stall_of(p) == stall_time; };
  const auto without_stall = [](nlohmann::json p) {
    p.erase("stall_time");
    return p.dump();
  };
  std::set<std::string> ended_at_long;  // the jobs (stall_time aside) with an outcome at the scale's stall rule
  for (const auto* list : {&all.jobs, &all.not_arrested})
    for (const auto& j : *list)
      if (here(j.params) && at_long(j.params)) ended_at_long.insert(without_stall(j.params));
  for (const auto& s : all.stalled)
    if (here(s.params) && at_long(s.params)) ended_at_long.insert(without_stall(s.params));
  const auto as_today = [&](nlohmann::json p) {
    p["N"] = 5000;
    p["Lx"] = 10.0;
    p["Ly"] = 10.0;
    if (stall_time > 0 && (at_long(p) || shorter(p))) p["stall_time"] = p.value("contact", "") == "hertz" ? 300.0 : 100.0;
    return p;
  };
  Data view;
  view.sources = all.sources;
  view.planned_seeds = all.planned_seeds;
  for (const auto& j : all.jobs)
    if (here(j.params) && !(shorter(j.params) && ended_at_long.count(without_stall(j.params))))
      view.jobs.push_back(j), view.jobs.back().params = as_today(j.params);
  const auto await_it = [&](const nlohmann::json& params, const std::string& id, const std::vector<std::string>& studies) {
    if (ended_at_long.count(without_stall(params))) return;
    view.awaiting.push_back(StalledJob{id, studies, params});
    view.awaiting.back().params = as_today(params);
  };
  // A job ended by the stall rule (or still flowing at its arrest angle) under a shorter rule waits.
  const auto ended_by_rule = [&](const auto& from, auto& into) {
    for (const auto& j : from) {
      if (!here(j.params)) continue;
      if (shorter(j.params)) {
        await_it(j.params, j.job_id, j.studies);
        continue;
      }
      into.push_back(j);
      into.back().params = as_today(j.params);
    }
  };
  ended_by_rule(all.not_arrested, view.not_arrested);
  ended_by_rule(all.stalled, view.stalled);
  for (const auto& u : all.unreadable)
    if (here(u.params)) view.unreadable.push_back(u), view.unreadable.back().params = as_today(u.params);
  for (auto& j : view.jobs) {  // a job's stalled neighbours, as load() marks them
    j.stalled_seeds.clear();
    for (const auto& s : view.stalled)
      if (without_seed(s.params) == without_seed(j.params)) j.stalled_seeds.push_back(static_cast<int>(s.params.value("seed", 0.0)));
    std::sort(j.stalled_seeds.begin(), j.stalled_seeds.end());
  }
  return view;
}

Data with_planned_seeds(const Data& all, int planned) {
  Data view;
  view.sources = all.sources;
  view.stalled = all.stalled;
  view.unreadable = all.unreadable;
  view.awaiting = all.awaiting;
  view.planned_seeds = planned;
  std::map<std::string, std::vector<const Job*>> points;
  for (const auto& j : all.jobs) points[without_seed(j.params).dump()].push_back(&j);
  std::set<const Job*> flowing;  // the jobs that did not arrest
  for (const auto& j : all.not_arrested) {
    points[without_seed(j.params).dump()].push_back(&j);
    flowing.insert(&j);
  }
  const auto arrested = [&](const Job* j) { return flowing.count(j) == 0; };
  std::map<std::string, std::set<int>> stalled;
  for (const auto& s : all.stalled) stalled[without_seed(s.params).dump()].insert(static_cast<int>(s.params.value("seed", 0.0)));
  for (const auto& [key, jobs] : points) {
    std::map<int, const Job*> by_seed;
    for (const Job* j : jobs) by_seed[j->seed()] = j;
    const std::set<int>& gone = stalled[key];
    std::vector<const Job*> counted;
    const int last = std::max(by_seed.rbegin()->first, gone.empty() ? 0 : *gone.rbegin());
    for (int s = 1; s <= last && static_cast<int>(counted.size()) < planned; ++s) {
      if (const auto it = by_seed.find(s); it != by_seed.end()) counted.push_back(it->second);
      else if (!gone.count(s)) break;  // a seed neither done nor stalled: the point waits for it
    }
    if (static_cast<int>(counted.size()) < planned) {
      view.incomplete.push_back({jobs.front()->job_id, without_seed(jobs.front()->params),
                                 static_cast<int>(counted.size()), planned});
      continue;
    }
    std::vector<int> extra;
    for (const auto& [s, j] : by_seed)
      if (std::find(counted.begin(), counted.end(), j) == counted.end()) extra.push_back(s);
    for (const Job* j : counted) {
      std::vector<Job>& to = arrested(j) ? view.jobs : view.not_arrested;
      to.push_back(*j);
      to.back().seeds_not_counted = extra;
    }
  }
  std::sort(view.jobs.begin(), view.jobs.end(), [](const Job& a, const Job& b) { return a.job_id < b.job_id; });
  std::sort(view.not_arrested.begin(), view.not_arrested.end(),
            [](const Job& a, const Job& b) { return a.job_id < b.job_id; });
  return view;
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
  for (const Job* j : p.jobs) p.values.push_back(value(*j));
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
