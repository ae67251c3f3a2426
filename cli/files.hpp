// Output files of the commands: written to a temporary and renamed, so a
// reader never sees half a file and a failed write leaves nothing behind.
#pragma once

#include <string>

namespace granstudy::cli {

void write_atomically(const std::string& path, const std::string& content);

}  // namespace granstudy::cli
