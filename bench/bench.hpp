// granstudy-bench's parts (bench.cpp: the options, the settle and main;
// lammps_run.cpp: LAMMPS on the same scene; dense.cpp: the dense phase and
// its piles). Internal to bench/.
#pragma once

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

namespace granstudy::bench {

using namespace granstudy;
namespace fs = std::filesystem;

// Heap allocations so far (the replaced operator new of bench.cpp counts them).
std::uint64_t heap_allocations();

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
  int progress_pairs = 0;  // --progress-ab: A/B pairs of the runner's progress rows on and off (progress_ab.cpp)
};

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

std::string cpu_model();
LammpsStart from_data(std::string file);
Timing lammps_run(const Options& o, const fs::path& dir, const std::string& tag, const LammpsStart& start,
                  bool halt, std::int64_t steps, std::string& final_data);
void print_row(const char* what, std::size_t n, const Timing& t);
void print_measure(const char* who, const Measurements& m);
GrainState tiled(const GrainState& s, int k);
std::size_t count_subnormals(const Simulation& sim);
Timing run_fixed(Simulation& sim, std::int64_t steps, StageProfile* prof);
void print_profile(const StageProfile& prof, std::int64_t steps, std::size_t n, double checkpoint_ns);
std::size_t resident_bytes();
std::string fmt_resident(double per_grain);
std::size_t array_bytes(const Simulation& sim);
void dense_phase(const Options& o, const fs::path& dir, const SimParams& p, const GrainState& pile,
                 double checkpoint_ns);
void print_cpu_and_scene(const Simulation& sim, const SimParams& p);
void dense_from_file(const Options& o, const fs::path& dir);
GrainState shifted(GrainState s, double fx, double fy);
void dense_copies(const Options& o);
void progress_ab(const Options& o, const fs::path& dir);

}  // namespace granstudy::bench
