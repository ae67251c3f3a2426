// The one pair loop (HOOMD's evaluator pattern): geometry, effective mass and
// image handling here; the force law in the Evaluator.
#pragma once

#include "engine/force.hpp"

namespace granstudy {

template <class Evaluator, bool Friction, class Visitor>
void for_each_contact(GrainState& s, NeighborList& nl, const ContactParams& cp, bool update_history,
                      Visitor&& visit) {
  const std::size_t n_mobile = s.n_mobile;
  const double Lx = s.Lx, Ly = s.Ly;
  const Vec3* __restrict x = s.x.data();
  const Vec3* __restrict v = s.v.data();
  const Vec3* __restrict w = s.omega.data();
  const double* __restrict rad = s.radius.data();
  const double* __restrict mass = s.mass.data();
  const std::int32_t* __restrict offset = nl.offset.data();
  const std::int32_t* __restrict partner = nl.partner.data();
  const std::int8_t* __restrict imx = nl.image_x.data();
  const std::int8_t* __restrict imy = nl.image_y.data();
  Vec3* shear = Friction ? nl.shear.data() : nullptr;

  for (std::size_t i = 0; i < n_mobile; ++i) {
    const Vec3 xi = x[i];
    const double ri = rad[i], mi = mass[i];
    for (auto k = offset[i]; k < offset[i + 1]; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const auto j = static_cast<std::size_t>(partner[kk]);
      const Vec3 del{xi.x - x[j].x - imx[kk] * Lx, xi.y - x[j].y - imy[kk] * Ly, xi.z - x[j].z};
      const double rsq = norm2(del);
      const double radsum = ri + rad[j];
      if (rsq >= radsum * radsum) {
        if constexpr (Friction) shear[kk] = Vec3{};  // the contact opened: forget s
        continue;
      }
      ContactInput c;
      c.del = del;
      c.rsq = rsq;
      c.radi = ri;
      c.radj = rad[j];
      // m_eff = m_i m_j/(m_i+m_j); against a fixed bed sphere m_eff = m_i (MODEL.md).
      c.meff = j >= n_mobile ? mi : mi * mass[j] / (mi + mass[j]);
      c.dv = v[i] - v[j];
      if constexpr (Friction) {
        c.wi = w[i];
        c.wj = w[j];
      }
      const ContactForce cf =
          Evaluator::template evaluate<Friction>(cp, c, Friction ? &shear[kk] : nullptr, update_history);
      visit(i, j, kk, c, cf);
    }
  }
}

}  // namespace granstudy
