// Subnormal numbers flushed to zero while an engine runs (docs/model.md-level
// convention, docs in engine/README.md "Subnormals"): a settling pile's
// velocities and relative motions decay exponentially for millions of steps
// and end up below 2.2e-308, where every operation on them takes a slow
// microcode path. Far below any physical scale (a velocity of 1e-308 d per
// sqrt(d/g)), so FTZ/DAZ changes no physics; it is deterministic, so it
// changes no reproducibility. Set on the calling thread for the guard's
// lifetime and restored after, so other code on the thread is unaffected.
#pragma once

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace granstudy {

class FlushSubnormals {
 public:
#if defined(__SSE2__)
  // MXCSR bit 15: flush-to-zero (results); bit 6: denormals-are-zero (inputs).
  static constexpr unsigned kBits = 0x8040u;
  explicit FlushSubnormals(bool enable = true) : saved_(_mm_getcsr()) {
    if (enable) _mm_setcsr(saved_ | kBits);
  }
  ~FlushSubnormals() { _mm_setcsr(saved_); }

 private:
  unsigned saved_;
#else
  explicit FlushSubnormals(bool = true) {}
#endif
 public:
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;
};

}  // namespace granstudy
