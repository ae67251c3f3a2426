#include "cli/files.hpp"

#include <filesystem>
#include <fstream>

#include "cli/args.hpp"

namespace granstudy::cli {

void write_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw UsageError("cannot write " + path);
    out << content;
    if (!out) {
      out.close();
      std::filesystem::remove(tmp);
      throw UsageError("write failed: " + path);
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace granstudy::cli
