// The dense phase: a settled pile (tiled, copied, or read from a data file)
// stepped by both codes, timed, profiled by stage, its bytes and allocations counted.
#include "bench/bench.hpp"

namespace granstudy::bench {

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
  const std::uint64_t a0 = heap_allocations();
  const auto t0 = std::chrono::steady_clock::now();
  // (Two calls, for the allocation count of the second half; each folded, as
  // a run's steps between its checks.)
  sim.step(steps / 2);
  const std::uint64_t a_half = heap_allocations();
  sim.step(steps - steps / 2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sim.set_profile(nullptr);
  const std::uint64_t a1 = heap_allocations();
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

}  // namespace granstudy::bench
