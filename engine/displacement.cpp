#include "engine/displacement.hpp"

namespace granstudy {

namespace {

// Every grain is checked (no early exit) so that the loop is SIMD: a max of
// squared displacements is exact in any order. A NaN position never compares
// greater: a NaN grain is caught by the run's failure check, and forces a
// rebuild through make_grid's check.
[[gnu::always_inline]] inline double max_moved2_loop(const GrainState& s, const Vec3* __restrict x0) {
  const Vec3* __restrict x = s.x.data();
  const std::size_t n = s.n_mobile;
  double worst = 0.0;
#pragma omp simd reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i].x - x0[i].x, dy = x[i].y - x0[i].y, dz = x[i].z - x0[i].z;
    const double d2 = dx * dx + dy * dy + dz * dz;
    worst = d2 > worst ? d2 : worst;
  }
  return worst;
}

double moved_sse2(const GrainState& s, const Vec3* x0) { return max_moved2_loop(s, x0); }
GRANSTUDY_TARGET_AVX2 double moved_avx2(const GrainState& s, const Vec3* x0) { return max_moved2_loop(s, x0); }
GRANSTUDY_TARGET_AVX512 double moved_avx512(const GrainState& s, const Vec3* x0) { return max_moved2_loop(s, x0); }

}  // namespace

// The largest squared displacement of a mobile grain from x0 (the same on every path).
double max_moved2(const GrainState& s, const std::vector<Vec3>& x0, SimdPath path) {
  switch (path) {
    case SimdPath::avx512: return moved_avx512(s, x0.data());
    case SimdPath::avx2: return moved_avx2(s, x0.data());
    case SimdPath::sse2: break;
  }
  return moved_sse2(s, x0.data());
}

}  // namespace granstudy
