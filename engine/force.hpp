// Force stage: zero the accumulators, run the pair loop once over the
// neighbor list with the contact law's kernel, add gravity.
#pragma once

#include <cstdint>
#include <optional>

#include "engine/contact.hpp"
#include "engine/neighbor.hpp"
#include "engine/contact_law.hpp"
#include "engine/integrate.hpp"
#include "engine/profile.hpp"
#include "engine/simd.hpp"
#include "engine/state.hpp"

namespace granstudy {

// Contact detection (pair_loop.hpp): one branchy loop over each owner's
// tested pairs; two branch-free passes over each owner's; or `flat`, the two
// passes over chunks of all contact candidates at once, each with its owner
// (the force stage only; elsewhere flat means two passes per owner).
// `automatic`: in the force stage, for more than kFlatPairs candidates
// (kFlatPairsFrictionless without friction), the faster of flat and one pass
// as timed in the run (DetectionTrial), else one pass; elsewhere two
// passes per owner for more than kTwoPassPairs tested pairs of which more
// than kTwoPassOpen are open, else one pass.
enum class Detection { automatic, one_pass, two_pass, flat };
// Why: a branch the CPU cannot predict costs. In a small pile the branch
// predictor learns the whole step (which pairs touch, how many candidates
// each owner has: the pattern repeats from step to step) and the branchy
// loop wins; past a few thousand grains it cannot, and only the flat passes
// have no branch on either (docs/performance.md, "Contact detection").
// Measured (docs/performance.md): with friction one pass still wins at
// 24,000 candidates of four distinct piles, flat at 54,000; without, flat
// wins at 24,000 and one pass at 6000.
constexpr std::size_t kFlatPairs = 40000;
constexpr std::size_t kFlatPairsFrictionless = 22000;
constexpr std::size_t kTwoPassPairs = 22000;
constexpr double kTwoPassOpen = 0.3;

// Past the thresholds either way may be the faster one: flat on a poured
// pile, whose touching pattern no predictor holds, one pass on a pile whose
// pattern repeats (tiled copies of one pile: docs/performance.md "Cost
// against N"), and where the crossing lies depends on the CPU. Likewise
// whether one pass gains by asking for the grains ahead (NeighborList::lead):
// it does where the grains' state is past the last-level cache, and loses
// the instructions where the state is in it (a tiled 18,000-grain pile: 4 %),
// a size that depends on the CPU too. So automatic detection times the three
// ways in the run itself: in two rounds of blocks of kTrialBlock steps (one
// pass asking ahead, one pass not, flat), the first kTrialWarm of each block
// not counted (the predictor and the caches settling in), and keeps the way
// of the lowest mean step time until the next trial. A way slower than
// kTrialDrop times the fastest in the first round has no block in the second
// (on a poured pile one pass costs 1.3 to 1.6 times flat: the trial's own
// cost halves). The trials come kTrialEvery steps apart, and twice as far apart
// each time one keeps the way the last kept, up to kTrialEveryMost; a change
// of way brings them back to kTrialEvery. Only the speed depends on it:
// every way gives the same bits.
inline constexpr std::int64_t kTrialEvery = 2000, kTrialEveryMost = 16000;
inline constexpr int kTrialBlock = 6, kTrialWarm = 2;
inline constexpr double kTrialDrop = 1.25;

// A way past the thresholds: the detection, and whether one pass asks ahead
// (flat always does, with a lead).
struct DetectionWay {
  Detection detection = Detection::flat;
  bool one_pass_ahead = true;
  bool operator==(const DetectionWay&) const = default;
};

class DetectionTrial {
 public:
  // The ways a trial times, in its blocks' order.
  static constexpr int kArms = 3;
  static constexpr DetectionWay kArm[kArms] = {
      {Detection::one_pass, true}, {Detection::one_pass, false}, {Detection::flat, true}};
  // The way the next force stage runs past the thresholds.
  DetectionWay way() const;
  // The step just taken: its seconds, and whether it may be counted (a
  // rebuild's step is not).
  void took(double seconds, bool counted);
  // Whether the next step is timed.
  bool timing() const { return since_trial_ >= every_; }
  DetectionWay kept() const { return kept_; }
  std::int64_t trials() const { return trials_; }
  // Steps from the end of one trial to the start of the next.
  std::int64_t every() const { return every_; }

 private:
  static constexpr int kBlocks = 2 * kArms;  // (block b times kArm[b % kArms])
  std::int64_t every_ = kTrialEvery;
  std::int64_t since_trial_ = kTrialEvery;  // (the first trial at the first step)
  int block_ = 0, step_in_block_ = 0;
  double seconds_[kArms] = {};  // by arm (kArm)
  int counted_[kArms] = {};
  bool dropped_[kArms] = {};
  DetectionWay kept_;
  std::int64_t trials_ = 0;
};

struct ForceSettings {
  ContactParams contact;
  ContactLaw law = ContactLaw::hooke;
  // Tangential forces on: the general path (history, torque, rotation). Off
  // only on the frictionless fast path (mu = 0 with fast_path).
  bool tangential = true;
  double gravity = 1.0;
  // Gravity's direction, (sin θ, 0, -cos θ) for an incline θ; at θ = 0 the
  // force is -m g z exactly as without an incline.
  double gravity_sin = 0.0, gravity_cos = 1.0;
  SimdPath simd = SimdPath::sse2;  // which compiled force-law kernel runs (same bits on every path)
  UniformGrains uniform;           // set from the state by Simulation (off: per-grain radii and masses)
  // How contact detection runs (pair_loop.hpp); every choice gives the same bits.
  Detection detection = Detection::automatic;
  // The way automatic detection takes in the force stage past the
  // thresholds (one pass or flat: DetectionTrial's, set by Simulation).
  Detection past_threshold = Detection::flat;
  // Whether one pass asks for the grains ahead (NeighborList::lead; flat
  // always does): past the thresholds the trial's, set by Simulation, else on.
  bool one_pass_ahead = true;
};

// What the force stage does to the tangential history: advance it by the
// step just taken (s += v_t dt, projected, put on the Coulomb cone), or hold
// it, at a start, where no step has been taken yet (as LAMMPS' setup does;
// tests/test_lammps_reference.cpp).
enum class History { advance, hold };

// Forces and torques on every mobile grain for the current positions and
// velocities. With a profile, charges its time to the detection, force-law
// and scatter stages. `since_candidates2`: the step's
// moved2_since_candidates (neighbor.hpp), if measured.
// With `turn` (integrate.hpp) the step is folded: each grain's step ends and
// the next begins as soon as its sums are complete (turn->moved2 out).
void compute_forces(GrainState& s, NeighborList& nl, const ForceSettings& fs, StageProfile* profile = nullptr,
                    std::optional<double> since_candidates2 = std::nullopt, History history = History::advance,
                    StepTurn* turn = nullptr);

}  // namespace granstudy
