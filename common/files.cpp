#include "common/files.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace granstudy::common {

void write_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw FileError("cannot write " + path + ": " + std::strerror(errno));
    out << content;
    out.flush();
    if (!out) {
      const int e = errno;
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw FileError("write failed: " + path + ": " + std::strerror(e));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FileError("cannot write " + path + ": " + ec.message());
  }
}

std::string not_regular_file_kind(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec == std::errc::too_many_symbolic_link_levels) return "a symbolic link loop";
  if (ec || !fs::exists(st) || fs::is_regular_file(st)) return {};
  switch (st.type()) {
    case fs::file_type::directory: return "a directory";
    case fs::file_type::fifo: return "a FIFO";
    case fs::file_type::character: return "a character device";
    case fs::file_type::block: return "a block device";
    case fs::file_type::socket: return "a socket";
    default: return "not a regular file";
  }
}

void require_regular_file(const std::string& path, const std::string& what) {
  if (const std::string kind = not_regular_file_kind(path); !kind.empty())
    throw FileError(path + ": " + what + " is " + kind + ", not a regular file");
}

std::string read_file(const std::string& path) {
  require_regular_file(path, "input");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace granstudy::common
