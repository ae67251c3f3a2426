#include "engine/force.hpp"

#include <algorithm>

#include "engine/contact_hertz.hpp"
#include "engine/contact_hooke.hpp"

namespace granstudy {

namespace {

template <class Evaluator, bool Friction>
void accumulate(GrainState& s, NeighborList& nl, const ContactParams& cp) {
  Vec3* __restrict f = s.f.data();
  Vec3* __restrict tq = s.torque.data();
  const double* __restrict rad = s.radius.data();
  for_each_contact<Evaluator, Friction>(
      s, nl, cp, true,
      [&](std::size_t i, std::size_t j, std::size_t, const ContactInput&, const ContactForce& cf) {
        f[i] += cf.force;
        f[j] -= cf.force;
        if constexpr (Friction) {
          tq[i] -= rad[i] * cf.n_cross_ft;
          tq[j] -= rad[j] * cf.n_cross_ft;
        }
      });
}

}  // namespace

void compute_forces(GrainState& s, NeighborList& nl, const ForceSettings& fs) {
  std::fill(s.f.begin(), s.f.end(), Vec3{});
  if (fs.friction) std::fill(s.torque.begin(), s.torque.end(), Vec3{});
  if (fs.law == ContactLaw::hooke) {
    if (fs.friction) accumulate<HookeContact, true>(s, nl, fs.contact);
    else accumulate<HookeContact, false>(s, nl, fs.contact);
  } else {
    if (fs.friction) accumulate<HertzContact, true>(s, nl, fs.contact);
    else accumulate<HertzContact, false>(s, nl, fs.contact);
  }
  // Gravity -m g z on mobile grains only.
  if (fs.gravity != 0.0)
    for (std::size_t i = 0; i < s.n_mobile; ++i) s.f[i].z -= s.mass[i] * fs.gravity;
}

}  // namespace granstudy
