// The force law over a batch, one compiled kernel per contact law x friction
// x mode x instruction set, chosen once per simulation (not per pair).
#pragma once

#include "engine/contact_batch.hpp"
#include "engine/contact_law.hpp"
#include "engine/simd.hpp"

namespace granstudy {

using ContactKernel = void (*)(const ContactParams&, ContactBatch&);

struct KernelChoice {
  ContactLaw law = ContactLaw::hooke;
  bool tangential = true;      // false: the frictionless fast path (no history, no torque)
  bool update_history = true;  // false: read-only (measurements at the final state)
  bool magnitudes = false;     // also |F_n| and |F_t| (measurements, tests)
  bool uniform = false;        // radii and m_eff from the batch's monodisperse constants (stepping only)
  SimdPath simd = SimdPath::sse2;
};

// The read-only and magnitude kernels exist only as SSE2 code with per-pair
// radii and masses (they run once per measurement); the stepping kernels
// exist for every SimdPath, with and without the monodisperse constants.
ContactKernel contact_kernel(const KernelChoice& choice);

}  // namespace granstudy
