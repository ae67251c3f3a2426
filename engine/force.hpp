// Force stage: zero the accumulators, run the pair loop once over the
// neighbor list with a contact evaluator, add gravity.
#pragma once

#include "engine/contact.hpp"
#include "engine/neighbor.hpp"
#include "engine/params.hpp"
#include "engine/state.hpp"

namespace granstudy {

struct ForceSettings {
  ContactParams contact;
  ContactLaw law = ContactLaw::hooke;
  bool friction = true;  // false: frictionless fast path (no history, torque, rotation)
  double gravity = 1.0;
};

// Forces and torques on every mobile grain for the current positions and
// velocities; updates the tangential history in the list.
void compute_forces(GrainState& s, NeighborList& nl, const ForceSettings& fs);

// The pair loop, written once for any evaluator. Visitor sees every touching
// pair (i, j, k, force) after its force is computed.
template <class Evaluator, bool Friction, class Visitor>
void for_each_contact(GrainState& s, NeighborList& nl, const ContactParams& cp, bool update_history,
                      Visitor&& visit);

}  // namespace granstudy

#include "engine/pair_loop.hpp"
