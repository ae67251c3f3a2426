#include "engine/force.hpp"

#include <algorithm>

#include "engine/pair_loop.hpp"

namespace granstudy {

void compute_forces(GrainState& s, NeighborList& nl, const ForceSettings& fs, StageProfile* profile,
                    std::optional<double> since_candidates2, History history) {
  StageClock clock(profile);
  const bool chose = refresh_candidates(s, nl, fs.simd, since_candidates2);
  clock.lap(chose ? Stage::candidate_choice : Stage::neighbor_check);
  std::fill(s.f.begin(), s.f.end(), Vec3{});
  if (fs.tangential) std::fill(s.torque.begin(), s.torque.end(), Vec3{});
  clock.lap(Stage::force_scatter);

  Vec3* __restrict f = s.f.data();
  Vec3* __restrict tq = s.torque.data();
  const double* __restrict rad = s.radius.data();
  PairLoopOptions opt;
  opt.profile = profile;
  opt.candidates = true;
  opt.update_history = history == History::advance;
  if (fs.tangential) {
    for_each_contact(s, nl, fs, opt,
                     [&](std::size_t i, std::size_t j, const ContactInput&, const ContactForce& cf) {
                       f[i] += cf.force;
                       f[j] -= cf.force;
                       tq[i] -= rad[i] * cf.n_cross_ft;
                       tq[j] -= rad[j] * cf.n_cross_ft;
                     });
  } else {
    for_each_contact(s, nl, fs, opt,
                     [&](std::size_t i, std::size_t j, const ContactInput&, const ContactForce& cf) {
                       f[i] += cf.force;
                       f[j] -= cf.force;
                     });
  }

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
