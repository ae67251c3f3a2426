// Hertzian evaluator: every stiffness and damping term of the Hooke law
// multiplied by sqrt(delta R_eff), R_eff = Ri Rj / (Ri + Rj) (docs/model.md;
// LAMMPS gran/hertz/history).
#pragma once

#include <cmath>

#include "engine/contact.hpp"

namespace granstudy {

struct HertzContact {
  template <bool Friction>
  [[gnu::always_inline]] static ContactForce evaluate(const ContactParams& p, const ContactInput& c, Vec3* shear, bool update_history) {
    const double radsum = c.radi + c.radj;
    const double delta = radsum - std::sqrt(c.rsq);
    const double reff = c.radi * c.radj / radsum;
    return spring_dashpot<Friction>(p, c, std::sqrt(delta * reff), shear, update_history);
  }
};

}  // namespace granstudy
