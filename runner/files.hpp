// Output files: written to a temporary beside the target and renamed, so a
// reader never sees half a file and a failed write leaves nothing behind.
#pragma once

#include <stdexcept>
#include <string>

namespace granstudy::runner {

struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws FileError naming the path and the cause.
void write_atomically(const std::string& path, const std::string& content);

// The whole file; throws FileError naming the path.
std::string read_file(const std::string& path);

}  // namespace granstudy::runner
