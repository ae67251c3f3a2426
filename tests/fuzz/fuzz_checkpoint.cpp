// Fuzz target: the checkpoint decoder. The input is a checkpoint payload;
// the target wraps it in a valid header and checksum (or the checksum would
// reject almost every input before the decoder runs), takes the parameters
// from the payload's own JSON, restores, and steps twice: a restored state
// must be safe to run. A CheckpointError (or a ParamError for the JSON) is the
// only acceptable failure.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/arithmetic.hpp"
#include "engine/checkpoint.hpp"
#include "engine/hash.hpp"
#include "engine/params.hpp"
#include "engine/simulation.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granstudy;
  const std::string payload(reinterpret_cast<const char*>(data), size);
  // The payload starts with the parameters: u64 length, canonical JSON.
  SimParams p;
  if (payload.size() < 8) return 0;
  std::uint64_t len = 0;
  std::memcpy(&len, payload.data(), 8);
  if (len > payload.size() - 8) return 0;
  try {
    const auto j = nlohmann::json::parse(payload.substr(8, len));
    if (!j.is_object()) return 0;
    for (const auto& [k, v] : j.items()) set_param_json(p, k, v);
    validate(p);  // a job's parameters always pass it before anything runs
  } catch (const nlohmann::json::exception&) {
    return 0;
  } catch (const ParamError&) {
    return 0;
  }
  std::string blob("GRANSTCK", 8);
  const std::uint32_t version = kCheckpointVersion, arithmetic = kArithmeticRevision;
  const std::uint64_t n = payload.size();
  blob.append(reinterpret_cast<const char*>(&version), 4);
  blob.append(reinterpret_cast<const char*>(&arithmetic), 4);
  blob.append(reinterpret_cast<const char*>(&n), 8);
  blob += payload;
  const std::uint64_t sum = fnv1a64(blob);
  blob.append(reinterpret_cast<const char*>(&sum), 8);
  try {
    Simulation sim = Simulation::restore(p, blob);
    (void)checkpoint_state_bytes(blob);
    if (sim.state().size() <= 20000) {
      try {
        sim.step();
        sim.step();
      } catch (const std::runtime_error&) {
        // A state that restores but blows up (a NaN position: "non-finite
        // grain position") fails its job cleanly; only a crash is a bug.
      }
    }
  } catch (const CheckpointError&) {
  }
  return 0;
}
