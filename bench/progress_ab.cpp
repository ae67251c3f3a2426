// --progress-ab R: what the runner's progress rows cost (issue 54, item 3).
// The bench scene's whole job (pour and settle, the dense phase most of its
// steps) runs through the runner R times with progress rows every 2 s (the
// default) and R times with none between checkpoints, the two taking turns in
// alternating order (AB, BA, ...), each into a fresh database. Printed: every
// pair, the median wall time of each, and the mean paired difference with its
// 95 % t-interval (of CPU time: a shared machine's other work adds wall time to one
// run, not CPU time); the two must end in the same packing (same steps, same z).
#include "bench/bench.hpp"

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <chrono>
#include <cmath>
#include <sys/resource.h>

#include "db/database.hpp"
#include "runner/runner.hpp"
#include "study/study.hpp"

namespace granstudy::bench {
namespace {

struct Outcome {
  double wall_s = 0.0;
  double cpu_s = 0.0;  // the process's user + system time: what the rows cost, less what a shared machine adds
  std::int64_t steps = 0;
  double z = 0.0;
};

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto sec = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return sec(u.ru_utime) + sec(u.ru_stime);
}

Outcome run_once(const Options& o, const fs::path& db_path, double progress_every) {
  fs::remove(db_path);
  fs::remove(db_path.string() + "-wal");
  fs::remove(db_path.string() + "-shm");
  nlohmann::ordered_json spec;
  spec["name"] = "progress-ab";
  spec["params"] = params_to_json(o.p);
  const study::Study s = study::parse_study(spec, "progress-ab (granstudy-bench)", ".");
  runner::RunOptions ro;
  ro.db_path = db_path.string();
  ro.jobs = 1;
  ro.checkpoint_every = o.checkpoint_every;
  ro.progress_every = progress_every;
  std::FILE* quiet = std::fopen("/dev/null", "w");
  ro.out = quiet ? quiet : stdout;
  const double cpu0 = process_cpu_s();
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = runner::run_study(s, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = process_cpu_s() - cpu0;
  if (quiet) std::fclose(quiet);
  if (rc != 0) throw std::runtime_error("the progress A/B job did not end done (exit " + std::to_string(rc) + ")");
  db::Database d(db_path.string(), db::OpenMode::read_only);
  db::Stmt st = d.prepare("SELECT steps, coordination_number FROM results");
  if (!st.step()) throw std::runtime_error("the progress A/B job has no results row");
  return {wall, cpu, st.int64(0), st.real(1)};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void progress_ab(const Options& o, const fs::path& dir) {
  std::printf("CPU: %s\n", cpu_model().c_str());
  std::printf("progress A/B: the bench scene's job (N = %zu, mu = %g, k_n = %g, seed %llu) through the runner, "
              "%d pairs, checkpoints every %g s\n  A: progress rows every 2 s (run's default)   B: none between "
              "checkpoints (--progress-every 0)\n",
              o.p.N, o.p.mu, o.p.kn, static_cast<unsigned long long>(o.p.seed), o.progress_pairs, o.checkpoint_every);
  std::vector<double> wall_a, wall_b, cpu_a, cpu_b, rel_cpu, rel_wall;
  for (int i = 0; i < o.progress_pairs; ++i) {
    Outcome with{}, without{};
    const fs::path db_a = dir / "progress-a.db", db_b = dir / "progress-b.db";
    if (i % 2 == 0) {
      with = run_once(o, db_a, 2.0);
      without = run_once(o, db_b, 0.0);
    } else {
      without = run_once(o, db_b, 0.0);
      with = run_once(o, db_a, 2.0);
    }
    if (with.steps != without.steps || with.z != without.z)
      throw std::runtime_error("progress rows changed the packing: " + std::to_string(with.steps) + " against " +
                               std::to_string(without.steps) + " steps");
    wall_a.push_back(with.wall_s);
    wall_b.push_back(without.wall_s);
    cpu_a.push_back(with.cpu_s);
    cpu_b.push_back(without.cpu_s);
    rel_cpu.push_back(with.cpu_s / without.cpu_s - 1.0);
    rel_wall.push_back(with.wall_s / without.wall_s - 1.0);
    std::printf("  pair %d (%s): A %.3f s  B %.3f s wall, A %.3f s  B %.3f s CPU: A/B - 1 = %+.2f %% CPU  "
                "(%lld steps, z %.4f both)\n",
                i + 1, i % 2 == 0 ? "AB" : "BA", with.wall_s, without.wall_s, with.cpu_s, without.cpu_s,
                100.0 * rel_cpu.back(), static_cast<long long>(with.steps), with.z);
  }
  std::printf("median wall: A %.3f s, B %.3f s; median CPU: A %.3f s, B %.3f s\n", median(wall_a), median(wall_b),
              median(cpu_a), median(cpu_b));
  std::printf("median paired A/B - 1: %+.2f %% CPU, %+.2f %% wall\n", 100.0 * median(rel_cpu), 100.0 * median(rel_wall));
  const std::size_t n = rel_cpu.size();
  if (n >= 2) {
    double mean = 0.0;
    for (double r : rel_cpu) mean += r / static_cast<double>(n);
    double ss = 0.0;
    for (double r : rel_cpu) ss += (r - mean) * (r - mean);
    const double se = std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
    const double t = boost::math::quantile(boost::math::students_t(static_cast<double>(n - 1)), 0.975);
    std::printf("mean paired A/B - 1 of CPU time: %+.2f %% +- %.2f %% (95 %% t-interval, %zu pairs); within 1 %%: %s\n",
                100.0 * mean, 100.0 * t * se, n,
                std::abs(mean) + t * se <= 0.01 ? "yes" : (std::abs(mean) - t * se > 0.01 ? "no" : "undecided"));
  }
}

}  // namespace granstudy::bench
