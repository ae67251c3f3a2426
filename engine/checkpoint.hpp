// Checkpoint format (version 2), little-endian (the machine's own byte order,
// which a static_assert in checkpoint.cpp requires to be little-endian):
//   "GRANSTCK"  u32 version  u64 payload_bytes  payload  u64 fnv1a64(everything before)
// The payload holds the parameters (as JSON, checked on restore), the step,
// the wall time so far, the stall watch (stall.hpp), every per-grain array
// and the neighbor list with its tangential history: restoring and
// continuing is bit-identical to never having stopped. Version 1 (a random
// generator's state where the stall watch is now) is still read.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace granstudy {

inline constexpr std::uint32_t kCheckpointVersion = 2;

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A checkpoint's physics: every byte but the wall time so far and the
// checksum over it. Two runs of one job give the same state bytes however
// fast they ran (the merge of shard databases compares them). Throws
// CheckpointError for a blob that is not a checkpoint of this version.
std::string checkpoint_state_bytes(std::string_view blob);


}  // namespace granstudy
