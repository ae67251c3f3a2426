// One simulation of the paper's protocol: pour, settle, stop at ke_stop.
// A Simulation owns all of its state (no globals), so many can run at once
// in one process, each on its own thread. One step, top to bottom:
//   integrate.cpp  initial_integrate   half kick, drift
//   neighbor.cpp   needs_rebuild / rebuild (wrap, sort, list, history)
//   force.cpp      compute_forces      pair loop + gravity
//   integrate.cpp  final_integrate     half kick
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "engine/force.hpp"
#include "engine/neighbor.hpp"
#include "engine/params.hpp"
#include "engine/profile.hpp"
#include "engine/simd.hpp"
#include "engine/stall.hpp"
#include "engine/state.hpp"
#include "engine/thermo.hpp"

namespace granstudy {

// did_not_arrest: a flow job whose KE stopped falling after its incline was
// lowered while the pile still flowed (stall.hpp still_flowing): measured and
// kept, a finding of its own, not a stalled spinner (docs/model.md "Flow arrest").
enum class RunStatus { converged, stalled, did_not_arrest, not_converged, failed, interrupted };
std::string_view to_string(RunStatus s);

struct RunProgress {
  std::int64_t step = 0;
  double ke_per_grain = 0.0;
  double ke_stop = 0.0;
  double steps_per_second = 0.0;  // over this call of run()
  double elapsed_s = 0.0;         // over this call of run()
  Thermo thermo;                  // the check's row of the job's history
  // Steps of the flow stage still to run (docs/model.md "Flow arrest"); 0
  // once it has ended, or without one. While it runs the KE is meant to
  // stay high: no ETA to ke_stop can be read from it.
  std::int64_t flow_steps_left = 0;
};

struct RunControl {
  // Called at every KE check; return false to pause (status interrupted).
  std::function<bool(const RunProgress&)> on_check;
};

struct RunResult {
  RunStatus status = RunStatus::not_converged;
  std::string reason;       // why, for anything but converged
  std::int64_t steps = 0;   // total steps of the simulation so far
  double ke_per_grain = 0.0;
  double wall_s = 0.0;      // all run() calls together, restored runs included
  double particle_steps_per_s = 0.0;
};

class Simulation {
 public:
  // The generated scene, or the start file named by p.start.
  explicit Simulation(const SimParams& p);
  // A given initial state (tests, imports).
  Simulation(const SimParams& p, GrainState initial);

  // n velocity-Verlet steps (subnormals flushed to zero meanwhile: fpenv.hpp).
  // The same bits as n calls of step(): between them the steps are folded
  // (integrate.hpp, StepTurn), which run() does too between its checks.
  void step(std::int64_t n = 1);
  // Step until KE per grain < ke_stop (checked every ke_check_every steps),
  // the KE stalls (stall.hpp), max_steps, a failure, or on_check asks to pause.
  RunResult run(const RunControl& control = {});

  const SimParams& params() const { return params_; }
  const GrainState& state() const { return state_; }
  const NeighborList& neighbors() const { return nl_; }
  const ForceSettings& force_settings() const { return force_; }
  std::int64_t steps() const { return step_; }
  double dt() const { return force_.contact.dt; }
  // The normal damping in use (gamma_n, or derived from eps once at setup).
  double gamma_n() const { return force_.contact.gamma_n; }
  double gamma_t() const { return force_.contact.gamma_t; }
  // Tangential forces, torques and rotation on (the general path); off on the
  // frictionless fast path.
  bool tangential_forces() const { return force_.tangential; }
  // Which compiled force-law kernel runs: the widest the CPU has unless
  // GRANSTUDY_SIMD says otherwise. Every path gives the same bits.
  SimdPath simd_path() const { return force_.simd; }
  void set_simd_path(SimdPath path);
  // Flush subnormals to zero while stepping (the default; docs/model.md
  // "Subnormal numbers"). Off only to measure what the flush saves: the
  // results are then no longer those of the default engine.
  void set_flush_subnormals(bool on) { flush_subnormals_ = on; }
  // How contact detection runs (force.hpp; automatic by default). Every
  // choice gives the same bits: a benchmark's switch, to measure the choice.
  void set_detection(Detection d) { force_.detection = d; }
  // Automatic detection's timed choice past the thresholds (force.hpp).
  const DetectionTrial& detection_trial() const { return detection_trial_; }
  // Fold the turn between steps into the force stage (the default) or run
  // it as passes of its own: the same bits, a benchmark's switch.
  void set_fold_steps(bool on) { fold_steps_ = on; }
  // Folded steps that bounded the grains' displacement from the contact
  // candidates' positions instead of measuring it, and the passes that
  // measured it because the bound had reached the limit (advance).
  std::int64_t bounded_steps() const { return bounded_steps_; }
  std::int64_t displacement_passes() const { return displacement_passes_; }
  // How many steps ahead the bound must stay under the limit for a folded
  // step to take it (kBoundLookahead by default; infinity: measure every
  // step; 0: bound until the limit, then measure by a pass). The same bits
  // either way: a benchmark's and a test's switch.
  void set_bound_lookahead(double steps) { bound_lookahead_ = steps; }
  // Charge each stage's time to `profile` from now on (nullptr: stop; the default).
  void set_profile(StageProfile* profile) { profile_ = profile; }
  double ke_per_grain() const;
  // The thermo of the current state (a history row; engine/thermo.hpp).
  Thermo thermo() const;
  double wall_seconds() const { return wall_s_; }

  // The complete state as a versioned, checksummed binary blob, and back.
  std::string checkpoint() const;
  static Simulation restore(const SimParams& p, std::string_view blob);

 private:
  Simulation(const SimParams& p, GrainState initial, bool build_list);
  void setup(bool build_list);
  void advance(std::int64_t n);  // n steps, without the floating-point guard
  Thermo thermo_with(double ke) const;  // thermo() for a KE already summed
  void set_incline();  // gravity's direction for the next force computation (flow_tilt, then tilt)
  std::string failure_reason() const;

  SimParams params_;
  GrainState state_;
  NeighborList nl_;
  NeighborScratch scratch_;
  ForceSettings force_;
  DetectionTrial detection_trial_;
  StallWatch stall_;
  std::int64_t step_ = 0;
  std::int64_t flow_steps_ = 0;  // the flow stage's steps (SimParams::flow_steps)
  double wall_s_ = 0.0;  // finished run() calls; checkpoint() adds the one in progress
  std::chrono::steady_clock::time_point run_start_{};
  bool in_run_ = false;
  StageProfile* profile_ = nullptr;
  bool flush_subnormals_ = true;
  bool fold_steps_ = true;
  std::int64_t bounded_steps_ = 0, displacement_passes_ = 0;
  // A folded step bounds the displacement (advance) while the bound would
  // stay under the candidates' limit for kBoundLookahead more steps at the
  // last step's speed: a pass that measures it costs about what a few
  // steps save. The margins: under the limit by far more than a measured
  // displacement's rounding, and a measured one taken a little up as the
  // start of a bound.
  static constexpr double kBoundLookahead = 8.0;
  static constexpr double kBoundMargin = 1e-9, kMeasuredMargin = 1e-12;
  double bound_lookahead_ = kBoundLookahead;

  friend struct CheckpointAccess;
};

}  // namespace granstudy
