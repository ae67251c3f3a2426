#include "study/shard.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace granstudy::study {

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("--shard " + text + ": " + why + " (expected I/N with 0 <= I < N, e.g. 0/4)");
  };
  if (slash == std::string::npos) throw bad("no '/'");
  const auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 7 || s.find_first_not_of("0123456789") != std::string::npos)
      throw bad("'" + s + "' is not a whole number");
    return std::stoi(s);
  };
  Shard sh{number(text.substr(0, slash)), number(text.substr(slash + 1))};
  if (sh.count < 1) throw bad("N must be at least 1");
  if (sh.index >= sh.count) throw bad("I must be less than N");
  return sh;
}

double estimated_cost(const SimParams& p) {
  const double friction_factor = p.mu == 0.0 ? 2.0 : 1.0;
  return static_cast<double>(std::max<std::int64_t>(p.N, 1)) * std::sqrt(p.kn) * (0.05 / p.dt_factor) *
         friction_factor;
}

std::vector<int> assign_shards(const std::vector<Job>& jobs, int count) {
  if (count < 1) throw std::invalid_argument("assign_shards: count must be >= 1");
  std::vector<double> cost(jobs.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) cost[k] = estimated_cost(jobs[k].params);
  std::vector<std::size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (cost[a] != cost[b]) return cost[a] > cost[b];
    return jobs[a].id < jobs[b].id;
  });
  std::vector<double> load(static_cast<std::size_t>(count), 0.0);
  std::vector<int> shard(jobs.size(), 0);
  for (const std::size_t k : order) {
    // min_element takes the first of equal loads: the lowest index.
    const auto least = std::min_element(load.begin(), load.end());
    shard[k] = static_cast<int>(least - load.begin());
    *least += cost[k];
  }
  return shard;
}

Study select_shard(const Study& study, const Shard& shard) {
  const std::vector<int> of = assign_shards(study.jobs, shard.count);
  Study out = study;
  out.jobs.clear();
  for (std::size_t k = 0; k < study.jobs.size(); ++k)
    if (of[k] == shard.index) out.jobs.push_back(study.jobs[k]);
  return out;
}

std::vector<double> shard_costs(const std::vector<Job>& jobs, int count) {
  const std::vector<int> of = assign_shards(jobs, count);
  std::vector<double> load(static_cast<std::size_t>(count), 0.0);
  for (std::size_t k = 0; k < jobs.size(); ++k) load[static_cast<std::size_t>(of[k])] += estimated_cost(jobs[k].params);
  return load;
}

}  // namespace granstudy::study
