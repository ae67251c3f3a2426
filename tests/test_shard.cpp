// Shards of a study: a partition of its jobs, independent of their order and
// of what has run, balanced by the cost model.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>

#include "study/shard.hpp"
#include "study/study.hpp"

using namespace granstudy;
using namespace granstudy::study;

namespace {

// Figure 7's shape: five [mu, eps] sets, k_n in half decades, two seeds.
Study fig7_like() {
  return parse_study(nlohmann::ordered_json::parse(R"({
    "name": "s", "params": {"N": 2000},
    "grid": {"seed": [1, 2, 3, 4], "kn": [2e5, 6.3246e5, 2e6, 6.3246e6, 2e7, 6.3246e7]},
    "cases": [{"mu": 0, "eps": 0.88}, {"mu": 0.5, "eps": 0.88}, {"mu": 0.5, "eps": 0.5},
              {"mu": 0.5, "eps": 0.26}, {"mu": 10, "eps": 0.26}]})"),
                     "s.json", ".");
}

}  // namespace

TEST(Shard, CostModel) {
  SimParams p;
  p.N = 2000;
  p.kn = 2e5;
  p.mu = 0.5;
  const double base = estimated_cost(p);
  p.kn = 2e7;
  EXPECT_DOUBLE_EQ(estimated_cost(p), 10.0 * base);  // steps grow as sqrt(k_n)
  p.mu = 0;
  EXPECT_DOUBLE_EQ(estimated_cost(p), 20.0 * base);  // a frictionless pile takes twice the steps
  p.N = 4000;
  EXPECT_DOUBLE_EQ(estimated_cost(p), 40.0 * base);
}

TEST(Shard, EveryJobInExactlyOneShardWhateverTheOrder) {
  const Study st = fig7_like();
  ASSERT_EQ(st.jobs.size(), 120u);
  for (int n : {1, 3, 7, 16}) {
    const std::vector<int> of = assign_shards(st.jobs, n);
    std::map<std::string, int> by_id;
    for (std::size_t k = 0; k < st.jobs.size(); ++k) {
      ASSERT_GE(of[k], 0);
      ASSERT_LT(of[k], n);
      by_id[st.jobs[k].id] = of[k];
    }
    // The shards partition the study.
    std::size_t total = 0;
    for (int i = 0; i < n; ++i) total += select_shard(st, {i, n}).jobs.size();
    EXPECT_EQ(total, st.jobs.size());
    // Shuffled jobs (another expansion order) land in the same shards.
    std::vector<Job> shuffled = st.jobs;
    std::mt19937 rng(7);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    const std::vector<int> again = assign_shards(shuffled, n);
    for (std::size_t k = 0; k < shuffled.size(); ++k) EXPECT_EQ(again[k], by_id.at(shuffled[k].id));
  }
}

TEST(Shard, BalancedByCostNotCount) {
  const Study st = fig7_like();
  for (int n : {2, 4, 8, 16}) {
    const std::vector<double> load = shard_costs(st.jobs, n);
    double total = 0, largest_job = 0;
    for (const auto& j : st.jobs) largest_job = std::max(largest_job, estimated_cost(j.params));
    for (double l : load) total += l;
    const double mean = total / n;
    const double most = *std::max_element(load.begin(), load.end());
    // Longest-processing-time first is within 4/3 of the best possible split,
    // which is at least max(mean, largest job).
    EXPECT_LE(most, 4.0 / 3.0 * std::max(mean, largest_job)) << n << " shards";
    // Here, with many small jobs, it is within 5 % of the mean.
    if (n <= 8) {
      EXPECT_LE(most, 1.05 * mean) << n << " shards";
    }
  }
}

TEST(Shard, ParseShard) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  EXPECT_THROW(parse_shard("5/5"), std::invalid_argument);
  EXPECT_THROW(parse_shard("1/0"), std::invalid_argument);
  EXPECT_THROW(parse_shard("1"), std::invalid_argument);
  EXPECT_THROW(parse_shard("-1/4"), std::invalid_argument);
  EXPECT_THROW(parse_shard("a/4"), std::invalid_argument);
}
