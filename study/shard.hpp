// Shards: a study's jobs split into N parts for N independent processes (the
// tasks of a Slurm array), balanced by estimated cost. The assignment depends
// only on the study's set of jobs (their identities and parameters), never on
// what has run, so every task computes the same split on its own.
#pragma once

#include <string>
#include <vector>

#include "study/study.hpp"

namespace granstudy::study {

struct Shard {
  int index = 0;  // 0 <= index < count (Slurm's array task id)
  int count = 1;
};

// "I/N" with 0 <= I < N; throws std::invalid_argument naming the text.
Shard parse_shard(const std::string& text);

// Relative cost of a job, for balancing: steps to settle grow as sqrt(k_n)/dt_factor
// (dt = dt_factor sqrt(m/k_n)), each step costs about N, and a frictionless
// pile takes about twice the steps of a frictional one (measured:
// docs/performance.md). Only ratios matter.
double estimated_cost(const SimParams& p);

// The shard of every job of `jobs` (same order): longest-processing-time
// first — jobs by falling cost (ties by identity) each to the least loaded
// shard (ties to the lowest index).
std::vector<int> assign_shards(const std::vector<Job>& jobs, int count);

// The study restricted to one shard's jobs (expansion order kept).
Study select_shard(const Study& study, const Shard& shard);

// Estimated cost of each shard, in the units of estimated_cost.
std::vector<double> shard_costs(const std::vector<Job>& jobs, int count);

}  // namespace granstudy::study
