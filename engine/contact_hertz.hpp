// Hertzian evaluator: every stiffness term of the Hooke law multiplied by
// sqrt(delta R_eff), R_eff = Ri Rj / (Ri + Rj), every damping term by
// (delta R_eff)^(1/4), so that the restitution does not depend on the impact
// velocity (Tsuji et al. 1992; restitution.hpp, docs/model.md "Contact law").
// LAMMPS gran/hertz/history scales the damping by sqrt(delta R_eff) too, which
// makes slow collisions nearly elastic.
#pragma once

#include <cmath>

#include "engine/contact.hpp"

namespace granstudy {

struct HertzContact {
  template <bool Tangential>
  [[gnu::always_inline]] static ContactForce evaluate(const ContactParams& p, const ContactInput& c, Vec3* shear, bool update_history) {
    const double radsum = c.radi + c.radj;
    const double delta = radsum - std::sqrt(c.rsq);
    const double reff = c.radi * c.radj / radsum;
    const double stiffness_scale = std::sqrt(delta * reff);
    return spring_dashpot<Tangential>(p, c, stiffness_scale, std::sqrt(stiffness_scale), shear, update_history);
  }
};

}  // namespace granstudy
