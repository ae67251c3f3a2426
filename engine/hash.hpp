// FNV-1a, 64 bit: the checksum of checkpoints and the job identity of the
// runner (a hash of the canonical parameters). Not cryptographic: it guards
// against corruption and names jobs, nothing more.
#pragma once

#include <cstdint>
#include <string_view>

namespace granstudy {

inline std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace granstudy
