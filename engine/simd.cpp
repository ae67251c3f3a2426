#include "engine/simd.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace granstudy {

std::string_view to_string(SimdPath path) {
  switch (path) {
    case SimdPath::sse2: return "sse2";
    case SimdPath::avx2: return "avx2";
    case SimdPath::avx512: return "avx512";
  }
  return "?";
}

SimdPath simd_path_from_string(std::string_view name) {
  for (SimdPath p : {SimdPath::sse2, SimdPath::avx2, SimdPath::avx512})
    if (name == to_string(p)) return p;
  throw std::invalid_argument("unknown SIMD path '" + std::string(name) + "' (choose sse2, avx2 or avx512)");
}

bool cpu_supports(SimdPath path) {
  switch (path) {
    case SimdPath::sse2: return true;  // part of x86-64
    case SimdPath::avx2: return __builtin_cpu_supports("avx2");
    case SimdPath::avx512: return __builtin_cpu_supports("avx512f");
  }
  return false;
}

std::vector<SimdPath> supported_simd_paths() {
  std::vector<SimdPath> out;
  for (SimdPath p : {SimdPath::sse2, SimdPath::avx2, SimdPath::avx512})
    if (cpu_supports(p)) out.push_back(p);
  return out;
}

SimdPath default_simd_path() {
  if (const char* env = std::getenv("GRANSTUDY_SIMD"); env && *env) {
    const SimdPath p = simd_path_from_string(env);
    if (!cpu_supports(p))
      throw std::invalid_argument("GRANSTUDY_SIMD=" + std::string(env) + ": this CPU does not support it");
    return p;
  }
  return supported_simd_paths().back();
}

}  // namespace granstudy
