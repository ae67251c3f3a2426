// Which instruction set the force law runs on. One portable binary carries
// the force-law kernel compiled for each (contact_kernels.cpp) and picks the
// widest the CPU has at run time; all give the same bits (contact_batch.hpp).
#pragma once

#include <string_view>
#include <vector>

// The function target attribute of the AVX-512 code: 512-bit vectors (GCC
// would otherwise prefer 256-bit ones; Clang has no such attribute option
// and uses 512-bit vectors for avx512f anyway).
#if defined(__clang__)
#define GRANSTUDY_TARGET_AVX512 __attribute__((target("avx512f")))
#else
#define GRANSTUDY_TARGET_AVX512 __attribute__((target("avx512f,prefer-vector-width=512")))
#endif
#define GRANSTUDY_TARGET_AVX2 __attribute__((target("avx2")))

namespace granstudy {

enum class SimdPath { sse2, avx2, avx512 };

std::string_view to_string(SimdPath path);
// Throws std::invalid_argument naming the value and the choices.
SimdPath simd_path_from_string(std::string_view name);

bool cpu_supports(SimdPath path);
// Every path this CPU can run, narrowest first (sse2 is always there on x86-64).
std::vector<SimdPath> supported_simd_paths();
// The widest supported path, unless the environment variable GRANSTUDY_SIMD
// names one (sse2, avx2, avx512: for tests and benchmarks); a named path the
// CPU lacks is an error.
SimdPath default_simd_path();

}  // namespace granstudy
