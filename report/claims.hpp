// The claims of the paper, kept once: each row says what the paper states,
// its value and stated error, the jobs (study) it is computed from, the test
// and its bar — written before any number was looked at — and the function
// that judges it from per-seed rows (docs/reproduction.md "How a claim is
// judged").
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "report/data.hpp"
#include "report/stats.hpp"

namespace granstudy::report {

enum class Verdict {
  reproduced,
  not_reproduced,
  open,     // the data are in but do not decide the test yet (a fit the points do not bound, one seed)
  not_run,  // no done job the claim needs
};
const char* to_string(Verdict v);

struct Outcome {
  Verdict verdict = Verdict::not_run;
  std::string ours;       // our value ± error, as the test reads it
  std::string statistic;  // the test's outcome: "0.9σ", "p = 0.21"
  std::string scale;      // N, box, pile height, seeds; where ours differs from the paper's scale it says so
  std::string note;       // why open or not run, what else a reader needs
  std::vector<std::string> sensitivity;  // the same test under another stated choice
  // The one number the test reads, where there is one (a point's mean, a
  // difference of two points), with its error: the report's finite-size line
  // compares it between the scales.
  std::optional<Estimate> estimate;
  std::string estimate_name;  // what it is: "z", "z(10) − z(1)"
  // Some of the points (μ, sets) the test names have no jobs at this scale:
  // not yet the scale's verdict (the paper's scale does not head the claim).
  bool parts_missing = false;
};

struct Claim {
  std::string id;         // stable: tests and the report's anchors use it
  std::string figure;     // "fig 2", "flow arrest"
  std::string statement;  // what the paper says, in its words where short
  std::string paper;      // the paper's value and stated error (or the error its digits imply)
  std::string study;      // the study file whose jobs it reads
  std::string test;       // what is computed and the bar
  std::function<Outcome(const Data&)> judge;
  // Seeds counted at each point (docs/reproduction.md "How a claim is judged",
  // rule b): the judge reads with_planned_seeds(data, planned_seeds).
  int planned_seeds = 4;
  // When its test was written and what data existed then (docs/reproduction.md
  // "How a claim is judged", item 2): printed in its section.
  std::string history =
      "its test is revision 2's (2026-12-24, after commit e54983f), written after the seeds then committed had run "
      "(2 at most points, 4–7 at figure 7b's and fig2_saturation's) and its revision-1 verdict was seen (tabled in "
      "docs/reproduction.md); the seeds it plans beyond those ran after it";
};

// Every claim, in the paper's order.
const std::vector<Claim>& claims();

// One claim judged on `all` with its planned seeds (rule b; `planned` caches
// the data each number of seeds reads): short of them it is open, what its
// done seeds give shown and marked, and short_of_seeds is set; a job that
// cannot be read, or jobs that make no points, leave it open, saying why.
Outcome judge_claim(const Claim& c, const Data& all, std::map<int, Data>& planned, bool& short_of_seeds);

}  // namespace granstudy::report
