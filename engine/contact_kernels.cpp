#include "engine/contact_kernels.hpp"

#include "engine/contact_hertz.hpp"
#include "engine/contact_hooke.hpp"

namespace granstudy {

namespace {

// The same template body, compiled for three instruction sets. GCC inlines
// evaluate_batch (default target) into each; -ffp-contract=off keeps FMA out
// even where the target has it, so the three give the same bits.
template <class Evaluator, bool Tangential, bool UpdateHistory, bool Magnitudes, bool Uniform = false>
void kernel_sse2(const ContactParams& p, ContactBatch& b) {
  evaluate_batch<Evaluator, Tangential, UpdateHistory, Magnitudes, Uniform>(p, b);
}

template <class Evaluator, bool Tangential, bool Uniform>
GRANSTUDY_TARGET_AVX2 void kernel_avx2(const ContactParams& p, ContactBatch& b) {
  evaluate_batch<Evaluator, Tangential, true, false, Uniform>(p, b);
}

template <class Evaluator, bool Tangential, bool Uniform>
GRANSTUDY_TARGET_AVX512 void kernel_avx512(const ContactParams& p, ContactBatch& b) {
  evaluate_batch<Evaluator, Tangential, true, false, Uniform>(p, b);
}

template <class Evaluator, bool Tangential, bool Uniform>
ContactKernel pick_step(SimdPath simd) {
  switch (simd) {
    case SimdPath::avx512: return &kernel_avx512<Evaluator, Tangential, Uniform>;
    case SimdPath::avx2: return &kernel_avx2<Evaluator, Tangential, Uniform>;
    case SimdPath::sse2: break;
  }
  return &kernel_sse2<Evaluator, Tangential, true, false, Uniform>;
}

template <class Evaluator, bool Tangential>
ContactKernel pick(const KernelChoice& c) {
  if (c.update_history && !c.magnitudes)
    return c.uniform ? pick_step<Evaluator, Tangential, true>(c.simd) : pick_step<Evaluator, Tangential, false>(c.simd);
  if (c.update_history) return &kernel_sse2<Evaluator, Tangential, true, true>;
  if (c.magnitudes) return &kernel_sse2<Evaluator, Tangential, false, true>;
  return &kernel_sse2<Evaluator, Tangential, false, false>;
}

}  // namespace

ContactKernel contact_kernel(const KernelChoice& c) {
  if (c.law == ContactLaw::hooke) return c.tangential ? pick<HookeContact, true>(c) : pick<HookeContact, false>(c);
  return c.tangential ? pick<HertzContact, true>(c) : pick<HertzContact, false>(c);
}

}  // namespace granstudy
