#include "engine/force.hpp"

#include <algorithm>

#include "engine/pair_loop.hpp"

namespace granstudy {

namespace {

// The contacts' forces and torques summed onto the grains, `turn` told as
// owners are done (pair_loop.hpp).
template <class Turn>
void sum_contacts(GrainState& s, NeighborList& nl, const ForceSettings& fs, const PairLoopOptions& opt, Turn&& turn) {
  Vec3* __restrict f = s.f.data();
  Vec3* __restrict tq = s.torque.data();
  const double* __restrict rad = s.radius.data();
  // With friction: forces and torques, the radius of grain i as radius(i).
  const auto with_torques = [&](auto radius) {
    for_each_contact(
        s, nl, fs, opt,
        [&](std::size_t i, std::size_t j, const ContactInput&, const ContactForce& cf) {
          f[i] += cf.force;
          f[j] -= cf.force;
          tq[i] -= radius(i) * cf.n_cross_ft;
          tq[j] -= radius(j) * cf.n_cross_ft;
        },
        turn);
  };
  if (fs.tangential && fs.uniform.on) {
    // Monodisperse: every radius is the constant (the same number), so the
    // scatter reads no radius of a partner the pair loop's fetch ahead left out.
    const double r = fs.uniform.radius;
    with_torques([r](std::size_t) { return r; });
  } else if (fs.tangential) {
    with_torques([rad](std::size_t i) { return rad[i]; });
  } else {
    for_each_contact(
        s, nl, fs, opt,
        [&](std::size_t i, std::size_t j, const ContactInput&, const ContactForce& cf) {
          f[i] += cf.force;
          f[j] -= cf.force;
        },
        turn);
  }
}

}  // namespace

DetectionWay DetectionTrial::way() const {
  if (!timing()) return kept_;
  return kArm[block_ % kArms];
}

void DetectionTrial::took(double seconds, bool counted) {
  if (!timing()) {
    ++since_trial_;
    return;
  }
  const int arm = block_ % kArms;
  if (counted && step_in_block_ >= kTrialWarm) {
    seconds_[arm] += seconds;
    ++counted_[arm];
  }
  if (++step_in_block_ < kTrialBlock) return;
  step_in_block_ = 0;
  const auto mean = [&](int a) { return seconds_[a] / counted_[a]; };
  // The arm of the lowest mean step time so far (the first on a tie), or -1
  // while some arm has counted no step.
  const auto best = [&] {
    if (!std::all_of(counted_, counted_ + kArms, [](int c) { return c > 0; })) return -1;
    int b = 0;
    for (int a = 1; a < kArms; ++a)
      if (mean(a) < mean(b)) b = a;
    return b;
  };
  if (++block_ == kArms)  // the first round over: its clear losers sit out the second
    if (const int b = best(); b >= 0)
      for (int a = 0; a < kArms; ++a) dropped_[a] = mean(a) > kTrialDrop * mean(b);
  while (block_ < kBlocks && dropped_[block_ % kArms]) ++block_;
  if (block_ < kBlocks) return;
  // Else the trial is over: the way kept stays where some arm counted nothing.
  if (const int b = best(); b >= 0) {
    const bool same = trials_ > 0 && kArm[b] == kept_;
    every_ = same ? std::min(2 * every_, kTrialEveryMost) : kTrialEvery;
    kept_ = kArm[b];
  }
  ++trials_;
  since_trial_ = 0;
  block_ = 0;
  std::fill(seconds_, seconds_ + kArms, 0.0);
  std::fill(counted_, counted_ + kArms, 0);
  std::fill(dropped_, dropped_ + kArms, false);
}

void compute_forces(GrainState& s, NeighborList& nl, const ForceSettings& fs, StageProfile* profile,
                    std::optional<double> since_candidates2, History history, StepTurn* turn) {
  StageClock clock(profile);
  const bool chose = refresh_candidates(s, nl, fs.simd, since_candidates2);
  clock.lap(chose ? Stage::candidate_choice : Stage::neighbor_check);
  // (A folded stage after a folded one: the mobile sums were zeroed as each
  // grain's step turned; the bed's still hold the last stage's.)
  const auto first = turn && turn->mobile_sums_zero ? static_cast<std::ptrdiff_t>(s.n_mobile) : 0;
  std::fill(s.f.begin() + first, s.f.end(), Vec3{});
  if (fs.tangential) std::fill(s.torque.begin() + first, s.torque.end(), Vec3{});
  clock.lap(Stage::force_scatter);

  PairLoopOptions opt;
  opt.profile = profile;
  opt.candidates = true;
  opt.update_history = history == History::advance;
  if (turn) {
    // Gravity and the turn of every grain as the loop leaves it behind.
    turn->gravity = fs.gravity;
    turn->gravity_sin = fs.gravity_sin;
    turn->gravity_cos = fs.gravity_cos;
    turn->moved2 = turn->speed_max = 0.0;
    const Vec3* x0 = nl.x_at_candidates.data();
    std::size_t turned = 0;
    sum_contacts(s, nl, fs, opt, [&](std::size_t upto) {
      if (upto <= turned) return;
      const TurnMaxima m = turn_grains(s, turned, upto, *turn, x0);
      turn->moved2 = std::max(turn->moved2, m.moved2);
      turn->speed_max = std::max(turn->speed_max, m.speed);
      turned = upto;
    });
    return;
  }
  sum_contacts(s, nl, fs, opt, NoTurn{});

  clock = StageClock(profile);
  // Gravity -m g z on mobile grains only; on an incline m g (sin θ, 0, -cos θ).
  if (fs.gravity != 0.0 && fs.gravity_sin == 0.0) {
    for (std::size_t i = 0; i < s.n_mobile; ++i) s.f[i].z -= s.mass[i] * fs.gravity;
  } else if (fs.gravity != 0.0) {
    const double gx = fs.gravity * fs.gravity_sin, gz = fs.gravity * fs.gravity_cos;
    for (std::size_t i = 0; i < s.n_mobile; ++i) {
      s.f[i].x += s.mass[i] * gx;
      s.f[i].z -= s.mass[i] * gz;
    }
  }
  clock.lap(Stage::force_scatter);
}

}  // namespace granstudy
