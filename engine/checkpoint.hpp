// Checkpoint format (version 3), little-endian (the machine's own byte order,
// which a static_assert in checkpoint.cpp requires to be little-endian):
//   "GRANSTCK"  u32 version  u32 arithmetic  u64 payload_bytes  payload  u64 fnv1a64(everything before)
// `arithmetic` is the engine's arithmetic revision that wrote it
// (engine/arithmetic.hpp): a checkpoint of another revision is refused
// (CheckpointError), so that no job mixes two arithmetics; versions 1 and 2
// have no such field and are of revision 1.
// The payload holds the parameters (as JSON, checked on restore), the step,
// the wall time so far, the stall watch (stall.hpp), every per-grain array
// and the neighbor list with its tangential history: restoring and
// continuing is bit-identical to never having stopped. Versions 1 (a random
// generator's state where the stall watch is now) and 2 are of revision 1,
// whose states this engine (revision 2) does not continue.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace granstudy {

inline constexpr std::uint32_t kCheckpointVersion = 3;

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A checkpoint's physics: every byte but the wall time so far and the
// checksum over it. Two runs of one job give the same state bytes however
// fast they ran (the merge of shard databases compares them). Throws
// CheckpointError for a blob that is not a checkpoint of this version.
std::string checkpoint_state_bytes(std::string_view blob);

// The arithmetic revision a checkpoint was written by (1 for versions 1 and 2).
// Throws CheckpointError for a blob that is not a checkpoint.
std::uint32_t checkpoint_arithmetic(std::string_view blob);


}  // namespace granstudy
