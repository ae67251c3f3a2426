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
#include <atomic>
#include <new>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <malloc.h>  // malloc_trim (glibc)

#include "engine/checkpoint.hpp"
#include "engine/measure.hpp"
#include "engine/pair_loop.hpp"
#include "engine/scene.hpp"
#include "engine/lammps_io.hpp"
#include "engine/simulation.hpp"
#include "cli/args.hpp"
#include "common/process.hpp"

using namespace granstudy;
namespace fs = std::filesystem;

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

namespace {

struct Options {
  SimParams p;
  std::int64_t dense_steps = 20000;
  std::int64_t pour_steps = 0;  // > 0: the pour mode
  bool lammps = true;
  std::string workdir = "bench-work";
  std::string lmp = "lmp";
  std::string simd;  // empty: the default path
  Detection detection = Detection::automatic;  // --detection
  double checkpoint_every = 60.0;  // the runner's default, to amortize one checkpoint
  bool keep_subnormals = false;
  bool unfolded = false;  // --unfolded: the turn between steps as passes of their own (Simulation::set_fold_steps)
  int repeat = 1;  // settles per code; the fastest counts (noise only adds time)
  int dense_repeat = 3;  // dense-phase runs per code; the fastest counts
  int tile = 1;    // the dense phase on the settled pile repeated tile x tile times in x and y
  int copies = 1;  // --copies: the dense phase as this many independent piles, stepped in turn
  bool lammps_settle = true;
  std::string dense_from;  // --dense-from: the dense phase only, from this data file
  std::string dense_out;   // --dense-out: granstudy's pile at the end of the dense phase, as a data file
  std::int64_t dense_warmup = 0;  // --dense-warmup: untimed steps by each code before the timed dense runs
  std::vector<std::uint64_t> seeds;  // --seeds: settle from one start per seed (default: the one of --set seed)
};

void usage() {
  std::puts(
      "usage: granstudy-bench [--set KEY=VALUE]... [--dense-steps N] [--pour-steps S] [--simd sse2|avx2|avx512]\n"
      "                       [--repeat R] [--dense-repeat R] [--tile K] [--no-lammps-settle] [--keep-subnormals]\n"
      "                       [--no-lammps] [--seeds S1,S2,...] [--lmp PATH] [--workdir DIR]\n"
      "                       [--dense-from FILE [--copies M]] [--dense-out FILE] [--dense-warmup W]\n"
      "                       [--detection one-pass|two-pass|flat|automatic] [--unfolded]\n"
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
      "Prints the CPU, the SIMD path, wall seconds, particle-steps per second (mobile grains x steps /\n"
      "loop seconds), granstudy's time per grain-step by stage, and the ratios to LAMMPS.");
}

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

struct Timing {
  std::int64_t steps = 0;
  double seconds = 0.0;
  std::uint64_t allocations = 0, allocations_late = 0;  // heap allocations in the run, and in its second half
  double ps_per_s(std::size_t n) const { return seconds > 0 ? static_cast<double>(steps) * n / seconds : 0.0; }
};

// Where a LAMMPS run starts, and what it leaves besides its data file.
struct LammpsStart {
  std::string file;             // a data file, or with `restart` a restart file (which keeps the contacts' history)
  bool restart = false;
  std::int64_t untimed = 0;     // steps run before the timed run (their Loop time line is not the one read)
  std::string write_restart;    // a restart file to write at the end (empty: none)
};
LammpsStart from_data(std::string file) {
  LammpsStart s;
  s.file = std::move(file);
  return s;
}

// LAMMPS from a data or restart file: to ke_stop (halt = true) or for a fixed number of steps.
Timing lammps_run(const Options& o, const fs::path& dir, const std::string& tag, const LammpsStart& start,
                  bool halt, std::int64_t steps, std::string& final_data) {
  const SimParams& p = o.p;
  const fs::path in = dir / ("in." + tag);
  final_data = (dir / ("lammps_" + tag + ".data")).string();
  {
    std::ofstream f(in);
    char buf[256];
    f << "# generated by granstudy-bench: the granstudy protocol in LAMMPS\n";
    if (start.restart) {
      // A restart file holds the units, box, atoms, groups, the pair style
      // with its per-contact history, and the timestep; not the neighbor,
      // communication or fix settings, given again below.
      f << "read_restart " << start.file << "\ncomm_modify vel yes\n";
    } else {
      f << "units lj\natom_style sphere\nboundary p p fm\ncomm_modify vel yes\n";
      f << "read_data " << start.file << "\n";
      f << "group mobile type 1\ngroup bed type 2\n";
    }
    std::snprintf(buf, sizeof buf, "neighbor %.17g bin\n", p.skin);
    f << buf << "neigh_modify delay 0 every 1 check yes exclude type 2 2\n";
    if (!start.restart) {
      std::snprintf(buf, sizeof buf, "pair_style gran/%s/history %.17g %.17g %.17g %.17g %.17g 1\n",
                    p.contact == ContactLaw::hooke ? "hooke" : "hertz", p.kn, p.kt(), p.gamma_n_effective(),
                    p.gamma_t_effective(), p.mu);
      f << buf << "pair_coeff * *\n";
      std::snprintf(buf, sizeof buf, "timestep %.17g\n", p.dt());
      f << buf;
    }
    f << "fix 1 mobile nve/sphere\n";
    std::snprintf(buf, sizeof buf, "fix 2 mobile gravity %.17g vector 0 0 -1\n", p.gravity);
    f << buf << "fix 3 bed freeze\n";
    f << "compute rke mobile erotate/sphere\ncompute tke mobile ke\n"
         "variable kepg equal (c_tke+c_rke)/count(mobile)\n"
         "thermo 100000\nthermo_style custom step atoms v_kepg\n";
    if (halt) {
      std::snprintf(buf, sizeof buf, "fix halt all halt %lld v_kepg < %.17g error continue\n",
                    static_cast<long long>(p.ke_check_every), p.ke_stop);
      f << buf;
    }
    if (start.untimed > 0) f << "run " << start.untimed << "\n";
    f << "run " << steps << "\n";  // (the last Loop time line: the one read below)
    f << "write_data " << final_data << "\n";
    if (!start.write_restart.empty()) f << "write_restart " << start.write_restart << "\n";
  }
  const std::string log = fs::absolute(dir / ("log." + tag)).string();  // the child runs in dir
  // No shell: LAMMPS gets its arguments as they are, in the run's directory.
  common::ProgramOptions in_dir;
  in_dir.working_directory = dir.string();
  in_dir.extra_environment = {{"OMP_NUM_THREADS", "1"}};
  const std::vector<std::string> argv = {o.lmp, "-in", in.filename().string(), "-log", log, "-screen", "none"};
  std::fprintf(stderr, "running LAMMPS in %s: OMP_NUM_THREADS=1 %s -in %s -log %s -screen none\n", dir.string().c_str(),
               o.lmp.c_str(), in.filename().string().c_str(), log.c_str());
  const common::ProcessResult r = common::run_program(argv, in_dir);
  if (r.exit_status != 0)
    throw std::runtime_error("LAMMPS failed (" + (r.exit_status < 0 ? r.err : "exit " + std::to_string(r.exit_status)) +
                             "); see " + log);
  std::ifstream lf(log);
  std::string line;
  std::regex loop(R"(Loop time of ([0-9.eE+-]+) on 1 procs for ([0-9]+) steps with ([0-9]+) atoms)");
  Timing t;
  std::smatch m;
  while (std::getline(lf, line))
    if (std::regex_search(line, m, loop)) {
      t.seconds = std::stod(m[1]);
      t.steps = std::stoll(m[2]);
    }
  if (t.steps == 0) throw std::runtime_error("no 'Loop time' line in " + log);
  return t;
}

void print_row(const char* what, std::size_t n, const Timing& t) {
  std::printf("  %-34s N=%-6zu steps=%-9lld %8.2f s  %.4g particle-steps/s\n", what, n,
              static_cast<long long>(t.steps), t.seconds, t.ps_per_s(n));
}

void print_measure(const char* who, const Measurements& m) {
  std::printf("  %-34s z = %.4f, phi_f = %.4f (bulk %lld grains)\n", who, m.coordination_number, m.phi_final,
              static_cast<long long>(m.n_bulk));
}

// The pile repeated k x k times in x and y: mobile grains first, then the bed
// (the engine's order), tags renumbered.
GrainState tiled(const GrainState& s, int k) {
  if (k == 1) return s;
  GrainState t;
  const std::size_t copies = static_cast<std::size_t>(k) * static_cast<std::size_t>(k);
  t.resize(s.size() * copies);
  t.n_mobile = s.n_mobile * copies;
  t.Lx = s.Lx * k;
  t.Ly = s.Ly * k;
  std::size_t mobile = 0, bed = t.n_mobile;
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b)
      for (std::size_t i = 0; i < s.size(); ++i) {
        const std::size_t to = s.is_bed(i) ? bed++ : mobile++;
        t.x[to] = Vec3{s.x[i].x + a * s.Lx, s.x[i].y + b * s.Ly, s.x[i].z};
        t.v[to] = s.v[i];
        t.omega[to] = s.omega[i];
        t.radius[to] = s.radius[i];
        t.mass[to] = s.mass[i];
        t.tag[to] = static_cast<std::int32_t>(to);
      }
  t.refresh_derived();
  return t;
}

std::size_t count_subnormals(const Simulation& sim) {
  std::size_t n = 0;
  auto scan = [&](const std::vector<Vec3>& a) {
    for (const Vec3& q : a)
      for (double d : {q.x, q.y, q.z}) n += std::fpclassify(d) == FP_SUBNORMAL ? 1 : 0;
  };
  const GrainState& s = sim.state();
  scan(s.x); scan(s.v); scan(s.omega); scan(s.f); scan(s.torque); scan(sim.neighbors().shear);
  return n;
}

// Steps a simulation for a fixed number of steps (no ke_stop), optionally profiled.
Timing run_fixed(Simulation& sim, std::int64_t steps, StageProfile* prof) {
  sim.set_profile(prof);
  const std::uint64_t a0 = g_allocations.load();
  const auto t0 = std::chrono::steady_clock::now();
  // (Two calls, for the allocation count of the second half; each folded, as
  // a run's steps between its checks.)
  sim.step(steps / 2);
  const std::uint64_t a_half = g_allocations.load();
  sim.step(steps - steps / 2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim.set_profile(nullptr);
  const std::uint64_t a1 = g_allocations.load();
  return {steps, s, a1 - a0, a1 - a_half};
}

void print_profile(const StageProfile& prof, std::int64_t steps, std::size_t n, double checkpoint_ns) {
  const double per = 1e9 / (static_cast<double>(steps) * static_cast<double>(n));
  std::printf("  granstudy time per grain-step by stage (ns):\n");
  for (std::size_t k = 0; k < kStageCount; ++k)
    std::printf("    %-20s %7.2f\n", std::string(to_string(static_cast<Stage>(k))).c_str(), prof.seconds[k] * per);
  if (checkpoint_ns > 0)  // (not measured for --dense-from)
    std::printf("    %-20s %7.2f   (one checkpoint every 60 s, amortized)\n", "checkpoint", checkpoint_ns);
  std::printf("    %-20s %7.2f\n", "total", prof.total() * per + checkpoint_ns);
}

// The dense phase: `pile` written to one data file and continued by both
// codes for --dense-steps (best of --dense-repeat each, taking turns); granstudy's time by stage.
// The resident set of this process, bytes (/proc/self/status VmRSS; 0 without /proc).
std::size_t resident_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;
  return 0;
}

// Steps the engine takes before its resident set is read (dense_phase).
constexpr std::int64_t kResidentSteps = 10;

std::string fmt_resident(double per_grain) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.0f resident bytes per grain (the set before it was made and after %lld steps)",
                per_grain, static_cast<long long>(kResidentSteps));
  return buf;
}

// The bytes the engine's state and neighbor list hold (their capacities):
// what the resident set should show at least, whatever the allocator reuses.
// (The list builder's scratch is not counted: it is the Simulation's own.)
std::size_t array_bytes(const Simulation& sim) {
  std::size_t b = 0;
  const auto add = [&b](const auto& v) { b += v.capacity() * sizeof(v[0]); };
  const GrainState& s = sim.state();
  add(s.x); add(s.v); add(s.omega); add(s.f); add(s.torque);
  add(s.radius); add(s.mass); add(s.tag); add(s.inv_mass); add(s.inv_inertia);
  const NeighborList& nl = sim.neighbors();
  add(nl.offset); add(nl.partner); add(nl.image_x); add(nl.image_y); add(nl.shear); add(nl.x_at_build);
  add(nl.candidate_offset); add(nl.candidate); add(nl.candidate_partner); add(nl.candidate_owner);
  add(nl.candidate_shift_x); add(nl.candidate_shift_y); add(nl.candidate_shear); add(nl.x_at_candidates);
  return b;
}

void dense_phase(const Options& o, const fs::path& dir, const SimParams& p, const GrainState& pile,
                 double checkpoint_ns) {
  const std::string dense_data = (dir / "dense.data").string();
  write_lammps_data(dense_data, pile);
  SimParams dp = p;
  dp.start = dense_data;
  // Each run gets a Simulation made from the data file, not a copy of one:
  // a copy's arrays have no room to grow, so its first steps would allocate
  // where a job's never do (a job makes its Simulation once).
  const auto configured = [&](Simulation s) {
    if (!o.simd.empty()) s.set_simd_path(simd_path_from_string(o.simd));
    s.set_flush_subnormals(!o.keep_subnormals);
    s.set_detection(o.detection);
    s.set_fold_steps(!o.unfolded);
    return s;
  };
  const auto make = [&]() { return configured(Simulation(dp)); };
  // The engine's resident set: what the process holds more once it is made
  // and has stepped (its candidates' arrays fill at the first step). Freed
  // memory goes back to the system first (the pile just read, a settle's
  // engine: malloc_trim), so that the engine's pages are new ones.
  malloc_trim(0);
  const std::size_t rss_before = resident_bytes();
  Simulation dense = make();
  dense.step(kResidentSteps);
  const std::size_t rss_after = resident_bytes();
  const std::size_t rss_engine = rss_after - std::min(rss_before, rss_after);
  // --dense-warmup W: each code first runs W steps from the file, untimed
  // and once (the two at the same time, one core each), and every timed run
  // starts from where its own code got, tangential history included (a
  // checkpoint; a LAMMPS restart file): a pile read from a data file has
  // lost its history and compacts as its friction builds again, so without
  // this the timed steps are of that transient, not of a static pile. Each
  // timed run then steps once untimed (LAMMPS too), so that its candidates'
  // arrays are made before the clock starts, as in a job's steps.
  std::string warm_blob;
  LammpsStart lammps_start = from_data(dense_data);
  if (o.dense_warmup > 0) {
    std::fprintf(stderr, "dense warm-up: %lld untimed steps by each code\n", static_cast<long long>(o.dense_warmup));
    Simulation warm = make();
    std::exception_ptr failed;
    std::thread granstudy_warm([&] {
      try {
        warm.step(o.dense_warmup);
        warm_blob = warm.checkpoint();
      } catch (...) {
        failed = std::current_exception();
      }
    });
    if (o.lammps) {
      std::string warm_data;
      const std::string restart = (dir / "lammps_warm.restart").string();
      LammpsStart warm_start = from_data(dense_data);
      warm_start.write_restart = restart;
      try {
        lammps_run(o, dir, "warm", warm_start, false, o.dense_warmup, warm_data);
      } catch (...) {
        granstudy_warm.join();
        throw;
      }
      lammps_start.file = restart;
      lammps_start.restart = true;
      lammps_start.untimed = 1;
    }
    granstudy_warm.join();
    if (failed) std::rethrow_exception(failed);
  }
  const auto start = [&]() {
    if (warm_blob.empty()) return make();
    Simulation s = configured(Simulation::restore(dp, warm_blob));
    s.step(1);
    return s;
  };
  Simulation dense_profiled = start();
  // Best of --dense-repeat (from the same state each time): a shared
  // machine's noise only ever adds time. The two codes take turns, so that
  // both see the same slow and fast spells of the machine.
  Timing dt, ld;
  std::string final_data;
  std::uint64_t allocations = 0, allocations_late = 0;  // during the timed steps of the runs, and their second halves
  for (int rep = 0; rep < o.dense_repeat; ++rep) {
    Simulation copy = start();
    const Timing t = run_fixed(copy, o.dense_steps, nullptr);
    allocations += t.allocations;
    allocations_late += t.allocations_late;
    if (rep == 0 || t.seconds < dt.seconds) dt = t;
    if (rep == o.dense_repeat - 1) dense = std::move(copy);
    if (o.lammps) {
      const Timing tl = lammps_run(o, dir, "dense", lammps_start, false, o.dense_steps, final_data);
      if (rep == 0 || tl.seconds < ld.seconds) ld = tl;
    }
  }
  StageProfile prof;
  const Timing dtp = run_fixed(dense_profiled, o.dense_steps, &prof);
  const std::string what = o.dense_from.empty() ? "the settled pile" : o.dense_from;
  const std::string after =
      o.dense_warmup > 0 ? " after " + std::to_string(o.dense_warmup) + " + 1 untimed (each code's own, history kept)" : "";
  std::printf("\ndense phase: %s%s%s, %lld steps%s from one data file, best of %d, the codes taking turns\n",
              what.c_str(), o.tile > 1 ? (" tiled " + std::to_string(o.tile) + " x " + std::to_string(o.tile)).c_str() : "",
              o.dense_from.empty() ? " kicked (KE 1e-3 per grain)" : "", static_cast<long long>(o.dense_steps),
              after.c_str(), o.dense_repeat);
  const std::size_t nd = dense.state().n_mobile;
  print_row("granstudy", nd, dt);
  std::size_t touching = 0;
  for_each_contact(dense.state(), dense.neighbors(), dense.force_settings(),
                   [&](std::size_t, std::size_t, std::size_t, const ContactInput&, const ContactForce&) { ++touching; });
  std::printf("  (listed pairs per grain %.2f, contact candidates %.2f, touching %.2f; candidates chosen %lld times, "
              "contact skin %g d)\n",
              static_cast<double>(dense.neighbors().pairs()) / nd,
              static_cast<double>(dense.neighbors().candidate.size()) / nd, static_cast<double>(touching) / nd,
              static_cast<long long>(dense.neighbors().candidate_choices), dense.neighbors().contact_skin);
  std::printf("  (the displacement from the candidates' positions bounded in %lld steps, measured by a pass of its own "
              "%lld times)\n",
              static_cast<long long>(dense.bounded_steps()), static_cast<long long>(dense.displacement_passes()));
  if (const DetectionTrial& trial = dense.detection_trial(); trial.trials() > 0)
    std::printf("  (automatic detection past the thresholds: %s kept after %lld timed trials)\n",
                trial.kept().detection == Detection::flat ? "flat"
                : trial.kept().one_pass_ahead           ? "one pass (asking ahead)"
                                                        : "one pass (not asking ahead)",
                static_cast<long long>(trial.trials()));
  // Should the engine still take pages freed before it (malloc_trim gives
  // back what it can), the resident set hardly grows: then say so.
  const double arrays = static_cast<double>(array_bytes(dense)) / nd;
  const double resident = static_cast<double>(rss_engine) / nd;
  std::printf("  memory: %.0f bytes per grain in the engine's arrays; %s; "
              "heap allocations in %lld timed steps: %llu, %llu of them in the second half of each run\n",
              arrays,
              resident >= 0.5 * arrays
                  ? fmt_resident(resident).c_str()
                  : "resident set not measurable in this run (the engine took pages freed before it that malloc_trim kept)",
              static_cast<long long>(o.dense_steps) * o.dense_repeat, static_cast<unsigned long long>(allocations),
              static_cast<unsigned long long>(allocations_late));
  print_profile(prof, dtp.steps, nd, checkpoint_ns);
  std::printf("    (profiled run %.2f s: the clock reads cost %.0f%%)\n", dtp.seconds,
              100.0 * (dtp.seconds - dt.seconds) / dt.seconds);
  if (!o.dense_out.empty()) {
    // Written beside and renamed over, so that a failed write leaves no half a file.
    const std::string part = o.dense_out + ".part";
    try {
      write_lammps_data(part, dense.state());
    } catch (...) {
      std::error_code ignored;
      fs::remove(part, ignored);  // (no partial file left beside it either)
      throw;
    }
    fs::rename(part, o.dense_out);
    std::printf("  (granstudy's pile after %lld dense steps written to %s)\n",
                static_cast<long long>(o.dense_steps + (o.dense_warmup > 0 ? o.dense_warmup + 1 : 0)), o.dense_out.c_str());
  }
  if (o.lammps) {
    print_row("LAMMPS gran/hooke/history", nd, ld);
    std::printf("  ratio granstudy / LAMMPS, particle-steps per second: %.2f\n", dt.ps_per_s(nd) / ld.ps_per_s(nd));
  }
}

// The options, read as the granstudy CLI reads its own (cli/args.hpp).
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

void print_cpu_and_scene(const Simulation& sim, const SimParams& p) {
  std::string paths;
  for (SimdPath s : supported_simd_paths()) paths += std::string(paths.empty() ? "" : " ") + std::string(to_string(s));
  std::printf("cpu: %s; SIMD path %s (this CPU: %s)\n", cpu_model().c_str(),
              std::string(to_string(sim.simd_path())).c_str(), paths.c_str());
  std::printf("scene: %zu grains, %g d x %g d, phi_i %g, mu %g, eps %g (gamma_n %.6g), k_n %g, %s, dt %.6g, "
              "ke_stop %g, skin %g\n",
              sim.state().n_mobile, p.Lx, p.Ly, p.phi_i, p.mu, p.eps, p.gamma_n_effective(), p.kn,
              std::string(to_string(p.contact)).c_str(), p.dt(), p.ke_stop, p.skin);
}

// --dense-from: the dense phase only, from a data file as it is.
void dense_from_file(const Options& o, const fs::path& dir) {
  const GrainState pile = tiled(read_lammps_data(o.dense_from), o.tile);
  std::printf("cpu: %s; SIMD path %s\n", cpu_model().c_str(),
              std::string(to_string(o.simd.empty() ? default_simd_path() : simd_path_from_string(o.simd))).c_str());
  std::printf("scene: %zu grains from %s, %g d x %g d, mu %g, eps %g, k_n %g, %s, dt %.6g\n", pile.n_mobile,
              o.dense_from.c_str(), pile.Lx, pile.Ly, o.p.mu, o.p.eps, o.p.kn,
              std::string(to_string(o.p.contact)).c_str(), o.p.dt());
  dense_phase(o, dir, o.p, pile, 0.0);
}

// The pile moved by (fx Lx, fy Ly) through its periodic box (the bed with it):
// the same pile, its grains met in another order once the engine sorts them.
GrainState shifted(GrainState s, double fx, double fy) {
  for (Vec3& q : s.x) {
    q.x = std::fmod(q.x + fx * s.Lx, s.Lx);
    q.y = std::fmod(q.y + fy * s.Ly, s.Ly);
  }
  return s;
}

// --copies M: the pile as one simulation; as M independent copies stepped in
// turn, one step each, every copy the same (one order of its grains, so one
// pattern of touching pairs, which the branch predictor can learn) and every
// copy shifted through the periodic box by its own offset (M orders); and
// tiled to the same N as one pile. Granstudy only, best of --dense-repeat
// each, taking turns. The copies keep every partner within one small pile,
// the best memory order there is: what they lose against the one pile is what
// a step costs when its grains outgrow the caches, whatever the order.
void dense_copies(const Options& o) {
  const int k = static_cast<int>(std::lround(std::sqrt(static_cast<double>(o.copies))));
  if (k * k != o.copies)
    throw cli::UsageError("--copies " + std::to_string(o.copies) +
                          ": a square (4, 9, ..., 49, 256), so that the pile tiled k x k has the same N");
  const GrainState pile = read_lammps_data(o.dense_from);
  const GrainState pile_tiled = tiled(pile, k);
  std::printf("cpu: %s; SIMD path %s\n", cpu_model().c_str(),
              std::string(to_string(o.simd.empty() ? default_simd_path() : simd_path_from_string(o.simd))).c_str());
  std::printf("scene: %zu grains from %s, %g d x %g d, mu %g, eps %g, k_n %g, %s, dt %.6g\n", pile.n_mobile,
              o.dense_from.c_str(), pile.Lx, pile.Ly, o.p.mu, o.p.eps, o.p.kn,
              std::string(to_string(o.p.contact)).c_str(), o.p.dt());
  const auto make = [&](const GrainState& g) {
    Simulation s(o.p, g);
    if (!o.simd.empty()) s.set_simd_path(simd_path_from_string(o.simd));
    s.set_flush_subnormals(!o.keep_subnormals);
    s.set_detection(o.detection);
    // Copies stepped in turn take one step at a time, which cannot fold
    // (Simulation::step(n)): all four arms unfolded, so that they compare.
    s.set_fold_steps(false);
    return s;
  };
  const auto in_turn = [&](bool each_shifted) {
    std::vector<Simulation> sims;
    sims.reserve(static_cast<std::size_t>(o.copies));
    for (int m = 0; m < o.copies; ++m) {
      // Offsets of a Kronecker sequence: no two copies alike.
      const double fx = each_shifted ? std::fmod(m * 0.6180339887498949, 1.0) : 0.0;
      const double fy = each_shifted ? std::fmod(m * 0.7548776662466927, 1.0) : 0.0;
      sims.push_back(make(each_shifted ? shifted(pile, fx, fy) : pile));
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (std::int64_t step = 0; step < o.dense_steps; ++step)
      for (Simulation& s : sims) s.step();
    return Timing{o.dense_steps, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
  };
  const auto best = [](Timing& b, const Timing& t, int rep) {
    if (rep == 0 || t.seconds < b.seconds) b = t;
  };
  Timing one, same, orders, tiled_pile;
  for (int rep = 0; rep < o.dense_repeat; ++rep) {
    Simulation s1 = make(pile);  // as many grain-steps as the copies: M times the steps
    best(one, run_fixed(s1, o.dense_steps * o.copies, nullptr), rep);
    best(same, in_turn(false), rep);
    best(orders, in_turn(true), rep);
    Simulation st = make(pile_tiled);
    best(tiled_pile, run_fixed(st, o.dense_steps, nullptr), rep);
  }
  const std::size_t n = pile.n_mobile, nk = n * static_cast<std::size_t>(o.copies);
  std::printf("\ndense phase: %lld steps, best of %d, the four taking turns\n", static_cast<long long>(o.dense_steps),
              o.dense_repeat);
  const std::string m = std::to_string(o.copies);
  print_row("one pile", n, one);
  print_row((m + " copies in turn, one order").c_str(), nk, same);
  print_row((m + " copies in turn, " + m + " orders").c_str(), nk, orders);
  print_row(("tiled " + std::to_string(k) + " x " + std::to_string(k)).c_str(), nk, tiled_pile);
  const auto more = [&](const Timing& t) { return 100.0 * (one.ps_per_s(n) / t.ps_per_s(nk) - 1.0); };
  std::printf("  time per grain-step against the one pile: copies, one order %+.0f%%; %s orders %+.0f%%; tiled %+.0f%%\n",
              more(same), m.c_str(), more(orders), more(tiled_pile));
}

// --pour-steps: both codes run S steps from the start file.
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
