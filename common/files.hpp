// Files, as every layer above the engine meets them. Output files are
// written to a temporary beside the target and renamed, so a reader never
// sees half a file and a failed write leaves nothing behind. An input must
// be a regular file: a FIFO would block its reader forever, /dev/zero never
// ends.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

namespace granstudy::common {

struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Throws FileError naming the path and the cause.
void write_atomically(const std::string& path, const std::string& content);

// The whole file; throws FileError naming the path (and refuses anything
// but a regular file, with its type named).
std::string read_file(const std::string& path);

// What `path` is when it exists and is not a regular file (after symlinks):
// "a directory", "a FIFO", "a character device", "a block device", "a
// socket", "a symbolic link loop", "not a regular file"; empty for a regular
// file or a missing path.
std::string not_regular_file_kind(const std::string& path);

// Throws FileError "<path> is a FIFO, not a regular file" unless `path` is a
// regular file or absent. `what` names the role ("study file", "database").
void require_regular_file(const std::string& path, const std::string& what);

}  // namespace granstudy::common
