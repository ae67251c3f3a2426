// Hookean (linear) spring-dashpot evaluator: LAMMPS gran/hooke/history.
#pragma once

#include "engine/contact.hpp"

namespace granstudy {

struct HookeContact {
  template <bool Tangential>
  [[gnu::always_inline]] static ContactForce evaluate(const ContactParams& p, const ContactInput& c, Vec3* shear, bool update_history) {
    return spring_dashpot<Tangential>(p, c, 1.0, 1.0, shear, update_history);
  }
};

}  // namespace granstudy
