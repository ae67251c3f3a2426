// granstudy-bench: the engine against LAMMPS (pair_style gran/hooke/history)
// on the same scene, in the same run, on the same CPU (printed):
//   settle  granstudy and LAMMPS settle one start file to ke_stop (same
//           parameters, same KE check every ke_check_every steps); wall time,
//           steps, particle-steps per second, z and phi_f of both final states;
//   dense   both codes continue granstudy's settled pile, kicked, for
//           --dense-steps steps from one data file (many contacts, no pour);
//           granstudy's time split by stage, per grain-step;
//   pour    with --pour-steps S instead: both codes run S steps from the start
//           file (for particle-steps per second against N, where a settle is
//           too long to wait for).
// Not part of ctest: run it on purpose.
#include "bench/bench.hpp"

#include <atomic>
#include <new>


// Heap allocations, counted by the replaced global operator new below, so
// that the benchmark can say whether the dense loop allocates (it must not).
// A counter of this executable's own; the engine keeps no global state.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
}  // namespace

// (GCC cannot see that this operator new takes its memory from malloc.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n > 0 ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace granstudy::bench {
std::uint64_t heap_allocations() { return g_allocations.load(); }
}  // namespace granstudy::bench

using namespace granstudy::bench;

namespace granstudy::bench {
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(colon + 2);
    }
  return "unknown CPU";
}
}  // namespace granstudy::bench

namespace {

void usage() {
  std::puts(
      "usage: granstudy-bench [--set KEY=VALUE]... [--dense-steps N] [--pour-steps S] [--simd sse2|avx2|avx512]\n"
      "                       [--repeat R] [--dense-repeat R] [--tile K] [--no-lammps-settle] [--keep-subnormals]\n"
      "                       [--no-lammps] [--seeds S1,S2,...] [--lmp PATH] [--workdir DIR]\n"
      "                       [--dense-from FILE [--copies M]] [--dense-out FILE] [--dense-warmup W]\n"
      "                       [--detection one-pass|two-pass|flat|automatic] [--unfolded] [--progress-ab R]\n"
      "\n"
      "Default scene: N = 2000 grains in 10 d x 10 d, phi_i = 0.13, mu = 0.5, eps = 0.88, k_n = 2e5,\n"
      "settled to ke_stop = 1e-8 (checked every 1000 steps) by granstudy and by LAMMPS from the same\n"
      "start file, then the settled pile continued by both for --dense-steps (default 20000).\n"
      "--pour-steps S: instead, both codes run S steps from the start file (no settle); granstudy prints\n"
      "its rate and the subnormal doubles in its state every S/10 steps.\n"
      "--repeat R: settle R times with each code, the two taking turns, and report the fastest of each\n"
      "(default 1). --dense-repeat R: the same for the dense phase (default 3).\n"
      "--seeds S1,S2,...: settle from one start file per seed (steps to ke_stop are chaotic: one start\n"
      "can take either code 25% more steps) and report the ratio of the summed wall times too; the\n"
      "dense phase continues the first seed's pile.\n"
      "--tile K: the dense phase runs on the settled pile repeated K x K times in x and y (a periodic\n"
      "pile stays static when tiled): e.g. N=5000 in 10 d x 10 d with --tile 2 is the paper's 20,000\n"
      "grains in 20 d x 20 d. --no-lammps-settle: LAMMPS runs the dense phase only.\n"
      "--dense-from FILE: no settle; the dense phase from a LAMMPS data file as it is (its velocities\n"
      "too; --tile applies), e.g. a bench-work/dense.data of an earlier run: to compare piles.\n"
      "--dense-out FILE: write granstudy's pile as its last dense run left it, as a data file (no\n"
      "tangential history, as every data file): e.g. a pile that has run 20,000 steps, to start the\n"
      "dense phases of another run from the state it reached.\n"
      "--dense-warmup W: each code first runs W untimed dense steps once (the two at the same time),\n"
      "and every timed dense run starts from its own code's state there, the contacts' tangential\n"
      "history included (granstudy a checkpoint, LAMMPS a restart file), and steps once untimed: a\n"
      "pile read from a data file has no history and compacts while its friction builds again.\n"
      "--copies M (with --dense-from, granstudy only; M a square): the pile as one simulation, as M\n"
      "independent copies stepped in turn one step each (all in one grain order, and each shifted\n"
      "through its box: M orders), and tiled to the same N: the copies keep every partner within one\n"
      "small pile, so what they lose against the one pile is the caches (one order) and the branch\n"
      "predictor (M orders), whatever the order of the grains.\n"
      "--detection one-pass|two-pass|flat|automatic: contact detection in one branchy pass, two\n"
      "branch-free passes per owner or over all candidates at once, or as the engine chooses (the\n"
      "default; the same bits each way): to measure the choice.\n"
      "--unfolded: granstudy ends each step and starts the next in passes over all grains after the\n"
      "force stage, instead of folded into it grain by grain (the same bits): to measure the fold.\n"
      "--keep-subnormals: granstudy without the flush-to-zero of subnormals (to measure what it saves).\n"
      "--progress-ab R: no LAMMPS; the scene's whole job through the runner R times with progress rows\n"
      "every 2 s (run's default) and R times with none between checkpoints, taking turns (AB, BA, ...):\n"
      "each pair, the medians, and the mean paired difference with its 95 % t-interval.\n"
      "Prints the CPU, the SIMD path, wall seconds, particle-steps per second (mobile grains x steps /\n"
      "loop seconds), granstudy's time per grain-step by stage, and the ratios to LAMMPS.");
}


Options read_options(int argc, char** argv, bool& help) {
  using cli::option_int;
  Options o;
  o.p.N = 2000;
  o.p.max_steps = 20'000'000;
  cli::Args a(argc, argv, 1);
  help = a.flag("help");
  if (help) return o;
  for (const auto& kv : a.values("set")) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw cli::UsageError("--set expects KEY=VALUE, got '" + kv + "'");
    set_param(o.p, kv.substr(0, eq), kv.substr(eq + 1));
  }
  if (auto v = a.value("dense-steps"); !v.empty()) o.dense_steps = cli::option_count("dense-steps", v, 1);
  if (auto v = a.value("pour-steps"); !v.empty()) o.pour_steps = cli::option_count("pour-steps", v, 1);
  if (auto v = a.value("repeat"); !v.empty()) o.repeat = option_int("repeat", v, 1);
  if (auto v = a.value("dense-repeat"); !v.empty()) o.dense_repeat = option_int("dense-repeat", v, 1);
  if (auto v = a.value("dense-warmup"); !v.empty()) o.dense_warmup = cli::option_count("dense-warmup", v, 1);
  if (auto v = a.value("tile"); !v.empty()) o.tile = option_int("tile", v, 1);
  if (auto v = a.value("copies"); !v.empty()) o.copies = option_int("copies", v, 1);
  if (auto v = a.value("progress-ab"); !v.empty()) o.progress_pairs = option_int("progress-ab", v, 1);
  o.simd = a.value("simd");
  if (auto v = a.value("detection"); !v.empty()) {
    if (v == "one-pass") o.detection = Detection::one_pass;
    else if (v == "two-pass") o.detection = Detection::two_pass;
    else if (v == "flat") o.detection = Detection::flat;
    else if (v != "automatic") throw cli::UsageError("--detection: one-pass, two-pass, flat or automatic, got '" + v + "'");
  }
  o.keep_subnormals = a.flag("keep-subnormals");
  o.unfolded = a.flag("unfolded");
  o.lammps_settle = !a.flag("no-lammps-settle");
  o.lammps = !a.flag("no-lammps");
  o.dense_from = a.value("dense-from");
  o.dense_out = a.value("dense-out");
  o.lmp = a.value("lmp", o.lmp);
  o.workdir = a.value("workdir", o.workdir);
  if (auto v = a.value("seeds"); !v.empty()) {
    std::stringstream list(v);
    for (std::string item; std::getline(list, item, ',');)
      o.seeds.push_back(static_cast<std::uint64_t>(cli::option_count("seeds", item, 0)));
  }
  if (o.copies > 1 && o.dense_from.empty()) throw cli::UsageError("--copies needs --dense-from");
  if (o.copies > 1 && o.tile > 1) throw cli::UsageError("--copies and --tile both set: --copies tiles the pile itself");
  if (o.copies > 1 && o.dense_warmup > 0) throw cli::UsageError("--dense-warmup is for the dense phase of both codes, not --copies");
  if (o.pour_steps > 0 && o.dense_warmup > 0) throw cli::UsageError("--dense-warmup is for the dense phase: not with --pour-steps");
  if (!o.dense_out.empty()) {
    if (o.copies > 1 || o.pour_steps > 0)
      throw cli::UsageError("--dense-out writes the pile of a dense phase: not with --copies or --pour-steps");
    // (Checked before the run, not after its hours.)
    const fs::path parent = fs::path(o.dense_out).parent_path();
    if (!parent.empty() && !fs::is_directory(parent))
      throw cli::UsageError("--dense-out " + o.dense_out + ": no directory " + parent.string());
  }
  const auto pos = a.positionals();
  a.finish();
  if (!pos.empty()) throw cli::UsageError("unexpected argument '" + pos[0] + "'");
  validate(o.p);
  return o;
}


void pour(const Options& o, const fs::path& dir, Simulation& sim, const std::string& start) {
  const std::size_t n = sim.state().n_mobile;
  StageProfile prof;
  std::printf("\npour: %lld steps from the start file%s\n", static_cast<long long>(o.pour_steps),
              o.keep_subnormals ? ", subnormals kept" : "");
  Timing ours;
  const std::int64_t window = std::max<std::int64_t>(1, o.pour_steps / 10);
  for (std::int64_t done = 0; done < o.pour_steps;) {
    const std::int64_t k = std::min(window, o.pour_steps - done);
    const Timing t = run_fixed(sim, k, &prof);
    done += k;
    ours.steps += t.steps;
    ours.seconds += t.seconds;
    std::printf("    step %-9lld %9.0f steps/s  KE/grain %.3g  subnormal doubles in the state: %zu\n",
                static_cast<long long>(done), t.seconds > 0 ? k / t.seconds : 0.0, sim.ke_per_grain(),
                count_subnormals(sim));
  }
  print_row("granstudy", n, ours);
  print_profile(prof, ours.steps, n, 0.0);
  if (!o.lammps) return;
  std::string final_data;
  const Timing lt = lammps_run(o, dir, "pour", from_data(start), false, o.pour_steps, final_data);
  print_row("LAMMPS gran/hooke/history", n, lt);
  std::printf("  ratio granstudy / LAMMPS, particle-steps per second: %.2f\n", ours.ps_per_s(n) / lt.ps_per_s(n));
}

struct SettleResult {
  Timing ours, lammps;  // lammps.seconds == 0 when LAMMPS did not settle
  Measurements m_ours, m_lammps;
};

// A settle of a large pile takes hours: it says where it is on stderr once a
// minute (step, KE per grain against ke_stop, rate), the table staying on
// stdout. One clock read per KE check: nothing the timing sees.
RunControl settle_progress(std::size_t n_mobile) {
  RunControl c;
  c.on_check = [next = 60.0, n_mobile](const RunProgress& p) mutable {
    if (p.elapsed_s < next) return true;
    next = p.elapsed_s + 60.0;
    std::fprintf(stderr, "  settling: step %lld, KE/grain %.2e -> %.2g, %.0f steps/s (%.3g particle-steps/s), %.0f s\n",
                 static_cast<long long>(p.step), p.ke_per_grain, p.ke_stop, p.steps_per_second,
                 p.steps_per_second * static_cast<double>(n_mobile), p.elapsed_s);
    return true;
  };
  return c;
}

// The settle (the fastest of --repeat runs from the same start; all end in
// the same state, bit for bit). The two codes take turns, so that both see
// the machine's slow and fast spells. `s` is left in granstudy's final state.
SettleResult settle(const Options& o, Simulation& s, const fs::path& sdir, const std::string& sstart,
                    const SimParams& sp, std::uint64_t seed) {
  const std::size_t n = s.state().n_mobile;
  const Simulation fresh = s;
  const bool with_lammps = o.lammps && o.lammps_settle;
  std::string final_data;
  SettleResult out;
  RunResult r;
  for (int rep = 0; rep < o.repeat; ++rep) {
    Simulation again = fresh;
    const RunResult ra = again.run(settle_progress(n));
    if (rep == 0 || ra.wall_s < r.wall_s) r = ra;
    if (rep == 0) s = std::move(again);
    if (with_lammps) {
      const Timing t = lammps_run(o, sdir, "settle", from_data(sstart), true, sp.max_steps, final_data);
      if (rep == 0 || t.seconds < out.lammps.seconds) out.lammps = t;
    }
  }
  out.ours = Timing{r.steps, r.wall_s};
  std::printf("\nsettle to ke_stop, seed %llu (status %s%s)\n", static_cast<unsigned long long>(seed),
              std::string(to_string(r.status)).c_str(),
              o.repeat > 1 ? (", fastest of " + std::to_string(o.repeat) + " runs per code, taking turns").c_str() : "");
  print_row("granstudy", n, out.ours);
  out.m_ours = measure(s);
  print_measure("  granstudy's final state", out.m_ours);
  if (!with_lammps) return out;
  print_row("LAMMPS gran/hooke/history", n, out.lammps);
  SimParams lp = sp;
  lp.start = final_data;
  out.m_lammps = measure(Simulation(lp));
  print_measure("  LAMMPS' final state (our measure)", out.m_lammps);
  std::printf("  ratio LAMMPS / granstudy, wall time to ke_stop: %.2f\n", out.lammps.seconds / out.ours.seconds);
  std::printf("  ratio granstudy / LAMMPS, particle-steps per second: %.2f\n",
              out.ours.ps_per_s(n) / out.lammps.ps_per_s(n));
  return out;
}

Simulation configured(const Options& o, const SimParams& p) {
  Simulation s(p);
  if (!o.simd.empty()) s.set_simd_path(simd_path_from_string(o.simd));
  s.set_flush_subnormals(!o.keep_subnormals);
  s.set_detection(o.detection);
  s.set_fold_steps(!o.unfolded);
  return s;
}

// --seeds: settle from one more start per seed; the summed times and the
// largest differences between the codes' packings.
void more_seeds(const Options& o, const fs::path& dir, const SimParams& p, const SettleResult& first) {
  Timing sum_ours = first.ours, sum_lmp = first.lammps;
  double dz = std::abs(first.m_ours.coordination_number - first.m_lammps.coordination_number);
  double dphi = std::abs(first.m_ours.phi_final - first.m_lammps.phi_final);
  double lo = first.lammps.seconds / first.ours.seconds, hi = lo;
  std::size_t k = 1;
  std::string list = std::to_string(p.seed);
  for (const std::uint64_t seed : o.seeds) {
    if (seed == p.seed) continue;
    SimParams sp = o.p;
    sp.seed = seed;
    const fs::path sdir = dir / ("seed-" + std::to_string(seed));
    fs::create_directories(sdir);
    const std::string sstart = (sdir / "start.data").string();
    write_lammps_data(sstart, build_scene(sp));
    sp.start = sstart;
    Simulation s = configured(o, sp);
    const SettleResult r = settle(o, s, sdir, sstart, sp, seed);
    sum_ours.steps += r.ours.steps;
    sum_ours.seconds += r.ours.seconds;
    sum_lmp.steps += r.lammps.steps;
    sum_lmp.seconds += r.lammps.seconds;
    if (r.lammps.seconds > 0) {
      dz = std::max(dz, std::abs(r.m_ours.coordination_number - r.m_lammps.coordination_number));
      dphi = std::max(dphi, std::abs(r.m_ours.phi_final - r.m_lammps.phi_final));
      lo = std::min(lo, r.lammps.seconds / r.ours.seconds);
      hi = std::max(hi, r.lammps.seconds / r.ours.seconds);
    }
    ++k;
    list += ',';
    list += std::to_string(seed);
  }
  std::printf("\nsettle over %zu starts (seeds %s)\n", k, list.c_str());
  std::printf("  granstudy  %lld steps in all, %.2f s\n", static_cast<long long>(sum_ours.steps), sum_ours.seconds);
  if (sum_lmp.seconds <= 0) return;
  std::printf("  LAMMPS     %lld steps in all, %.2f s\n", static_cast<long long>(sum_lmp.steps), sum_lmp.seconds);
  std::printf("  ratio LAMMPS / granstudy, summed wall time to ke_stop: %.2f (per start %.2f to %.2f)\n",
              sum_lmp.seconds / sum_ours.seconds, lo, hi);
  std::printf("  ratio of summed steps LAMMPS / granstudy: %.3f; largest |z difference| %.4f, |phi_f "
              "difference| %.4f\n",
              static_cast<double>(sum_lmp.steps) / static_cast<double>(sum_ours.steps), dz, dphi);
}

// One checkpoint of the settled pile, per grain-step amortized over the
// runner's default interval (ns).
double checkpoint_cost(const Options& o, const Simulation& sim, const Timing& ours) {
  const std::size_t n = sim.state().n_mobile;
  const auto c0 = std::chrono::steady_clock::now();
  const std::string blob = sim.checkpoint();
  const double cp_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  const double steps_per_interval = ours.ps_per_s(n) / static_cast<double>(n) * o.checkpoint_every;
  std::printf("\ncheckpoint of the settled pile: %zu bytes in %.1f ms\n", blob.size(), cp_s * 1e3);
  return cp_s * 1e9 / (steps_per_interval * static_cast<double>(n));
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each line as it is printed, also into a file
  try {
    bool help = false;
    const Options o = read_options(argc, argv, help);
    if (help) {
      usage();
      return 0;
    }
    const fs::path dir = fs::absolute(o.workdir);
    fs::create_directories(dir);
    if (o.progress_pairs > 0) {
      progress_ab(o, dir);
      return 0;
    }
    if (o.copies > 1) {
      dense_copies(o);
      return 0;
    }
    if (!o.dense_from.empty()) {
      dense_from_file(o, dir);
      return 0;
    }
    const std::string start = (dir / "start.data").string();
    write_lammps_data(start, build_scene(o.p));
    SimParams p = o.p;
    p.start = start;
    Simulation sim = configured(o, p);
    print_cpu_and_scene(sim, p);
    if (o.pour_steps > 0) {
      pour(o, dir, sim, start);
      return 0;
    }
    const SettleResult first = settle(o, sim, dir, start, p, p.seed);
    if (o.seeds.size() > 1 || (o.seeds.size() == 1 && o.seeds[0] != p.seed)) more_seeds(o, dir, p, first);
    const double checkpoint_ns = checkpoint_cost(o, sim, first.ours);
    // The dense phase: the settled pile, kicked so that every contact is
    // active, continued by both codes from one data file.
    GrainState kicked = tiled(sim.state(), o.tile);
    set_initial_velocities(kicked, 1e-3, 99);
    dense_phase(o, dir, p, kicked, checkpoint_ns);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granstudy-bench: error: %s\n", e.what());
    return 2;
  }
}

