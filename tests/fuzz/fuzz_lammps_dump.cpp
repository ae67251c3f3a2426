// Fuzz target: a LAMMPS text dump, as `granstudy measure` reads it. A
// StartFileError naming the line is the only acceptable failure.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "engine/lammps_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    (void)granstudy::read_lammps_dump(in, "fuzz.dump");
  } catch (const granstudy::StartFileError&) {
  }
  return 0;
}
