// What the report reads: every done job of the databases it is given, one row
// per job with its parameters and results, and the distributions the claims
// need. Per-seed rows only: a figure's CSV is never read (the report judges
// the data, not a drawing of it).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granstudy::report {

struct Bin {
  double lo = 0, hi = 0, value = 0;
};

// One done job: its canonical parameters (defaults filled in) and what it measured.
struct Job {
  std::string job_id;
  std::string source;                // the first database file that holds it
  std::vector<std::string> studies;  // every study of every database that holds it
  nlohmann::json params;
  double coordination_number = 0, phi_final = 0, surface_height = 0, sliding_fraction = 0;
  double box_x = 0, box_y = 0;
  int n_mobile = 0, n_bulk = 0;
  std::int64_t steps = 0;              // time steps to the end, all stages (the run length)
  double dt = 0;                       // the time step, sqrt(d/g)
  double mean_overlap = 0, max_overlap = 0;  // over the contacts at the end, d
  double ke_per_grain = 0;             // at the end, mgd
  double wall_s = 0;                   // wall seconds of all its attempts (not compared between files: merge keeps either)
  std::int64_t bulk_contacts = 0;    // what the contact-force histograms are fractions of
  std::map<std::string, std::vector<Bin>> distributions;  // by kind, in bin order
  // Seeds of the stalled jobs with this job's parameters but the seed: left out
  // of every point, and each claim says so (a point's seeds are a selection).
  std::vector<int> stalled_seeds;
  // Done seeds of its point beyond the claim's plan: shown, never counted
  // (with_planned_seeds; empty in the data as loaded).
  std::vector<int> seeds_not_counted;

  double num(const std::string& key) const;  // a numeric parameter
  int seed() const { return static_cast<int>(num("seed")); }
};

// A stalled job (engine/stall.hpp): measured and kept, but no packing of the
// protocol, so no claim reads it; it is counted where it is left out.
struct StalledJob {
  std::string job_id;
  std::vector<std::string> studies;
  nlohmann::json params;  // canonical, as Job::params
};

// A done job whose results are no measurement (db/stored_values.hpp: NULL,
// not a number, infinite, out of range): in no point; a claim that would
// read it is open, and names it.
struct UnreadableJob {
  std::string job_id;
  std::string source;  // the database file
  std::string why;
  nlohmann::json params;  // canonical, as Job::params
};

// A point (the jobs that differ only by seed) with fewer done seeds than a
// claim plans: no claim reads it yet (with_planned_seeds).
struct IncompletePoint {
  std::string job_id;      // one of its done jobs, to name it
  nlohmann::json params;   // canonical, without the seed
  int counted = 0, planned = 0;
};

struct Data {
  std::vector<std::string> sources;     // the database files read, as given
  std::vector<Job> jobs;                // by job id
  // Flow jobs still flowing at their arrest angle (state did_not_arrest,
  // docs/model.md "Flow arrest"), by job id: no packing, so in no point, but
  // each is a seed of its point (with_planned_seeds) and the arrest claims
  // count them (select_not_arrested).
  std::vector<Job> not_arrested;
  std::vector<StalledJob> stalled;      // by job id; not in `jobs`
  std::vector<UnreadableJob> unreadable;  // by job id; not in `jobs`
  int planned_seeds = 0;                  // 0: every done seed (as loaded); else with_planned_seeds's n
  std::vector<IncompletePoint> incomplete;  // with_planned_seeds: points short of n
  // at_scale with a longer stall rule: jobs that stalled (or did not arrest) under a
  // shorter one and have no outcome at it yet (their point waits for their continuation).
  std::vector<StalledJob> awaiting;
};

// A claim selected a job whose results cannot be read, or a point short of
// its planned seeds: the claim is open.
struct UnreadableJobSelected : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct IncompletePointSelected : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The data a claim with `planned` seeds a point reads (docs/reproduction.md
// "How a claim is judged", rule b): of each point, seeds 1, 2, … in order, a
// stalled seed replaced by the next one, a seed that did not arrest counted
// (kept in not_arrested: the arrest claims weigh it), until `planned` are counted; done
// seeds after those are kept on the counted jobs as seeds_not_counted (shown,
// never counted), so adding seeds cannot move a verdict. A point that reaches
// a seed neither done nor stalled first is incomplete: selecting it throws
// IncompletePointSelected. Unreadable jobs stay as they are.
Data with_planned_seeds(const Data& all, int planned);
// The jobs of one scale (N grains in Lx d × Ly d), with those three parameters
// rewritten to today's scene (N = 5000 in 10 d × 10 d: analysis.hpp `scene`),
// so that every claim reads them as it reads today's; their results (n_mobile,
// box_x, box_y) keep the truth, and each claim's scale states it. The paper's
// scale is N = 20 000 in 20 d × 20 d (issue 52: the claims judged side by side).
//
// With `stall_time` > 0 the scale's stall rule waits that long (docs/reproduction.md
// rule b: the paper's scale, kPaperScaleStallTime): a job that ended done under a
// shorter stall_time is that job under the longer one (the rule only ends a run:
// a pile that never held its KE for the shorter time never held it for the
// longer, so the bits are the same); one that stalled (or did not arrest) under a
// shorter one has no outcome here until its continuation at `stall_time` ends
// (db/study_life.cpp continues it from where it stopped). A job at `stall_time`
// then reads as the scene's stall rule (Hooke 100, Hertz 300, analysis.hpp `scene`).
Data at_scale(const Data& all, int n, double lx, double ly, double stall_time = 0);
// The paper's scale's stall rule, √(d/g): its frictionless piles of 20 d × 20 d
// stalled at 100 five times in six at ε = 0.26 (docs/reproduction.md rule b).
inline constexpr double kPaperScaleStallTime = 300;

// The databases disagree on a job (done in two with different results), or
// one holds parameters that cannot be read: no report from them.
struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Every done job (state 'done'; stalled jobs are left out, as in the figures,
// and listed in `stalled`) of each database, read-only. A job in two files is
// read once (the first); its study lists are joined; if its results differ
// between them, DataError names the job and both files (as merge refuses).
Data load(const std::vector<std::string>& db_paths);

// The jobs a claim is computed from: every parameter in `where` as given
// (numbers compared to 1e-9 relative, strings exactly), and otherwise the
// paper's scene where not named: see claims.cpp `scene`.
using Where = nlohmann::json;

// A job's parameters but its seed: what the jobs of one point share.
nlohmann::json without_seed(nlohmann::json params);
// Throws UnreadableJobSelected naming the job, its file and why when an
// unreadable job matches `where`, IncompletePointSelected when a point short
// of its planned seeds does.
std::vector<const Job*> select(const Data& data, const Where& where);
// The same, unreadable jobs left out: for drawings, whose captions say so.
std::vector<const Job*> select_readable(const Data& data, const Where& where);
// The jobs of `where` that did not arrest (among the planned seeds, in a
// with_planned_seeds view).
std::vector<const Job*> select_not_arrested(const Data& data, const Where& where);

// A point: the jobs that differ only by seed, with the mean over seeds and
// its standard error (NaN with one seed).
struct Point {
  std::vector<const Job*> jobs;  // by seed
  std::vector<double> values;    // the value of each, in the same order
  double mean = 0, stderr_ = 0;
  int seeds() const { return static_cast<int>(jobs.size()); }
};
// Jobs grouped into points by the value of `key` (ascending). Within a point
// every parameter other than the seed must agree, or std::runtime_error names
// the two jobs and the parameter (point_of too).
std::map<double, Point> points_by(const std::vector<const Job*>& jobs, const std::string& key,
                                  const std::function<double(const Job&)>& value);
Point point_of(const std::vector<const Job*>& jobs, const std::function<double(const Job&)>& value);

}  // namespace granstudy::report
