#include "cli/progress.hpp"

#include <cstdio>
#include <unistd.h>

namespace granstudy::cli {

ProgressLine::ProgressLine() : tty_(isatty(STDERR_FILENO) != 0), interval_(tty_ ? 0.2 : 10.0) {}

void ProgressLine::update(const std::string& text) {
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  shown_ = true;
  if (tty_) std::fprintf(stderr, "\r\033[K%s", text.c_str());
  else std::fprintf(stderr, "%s\n", text.c_str());
  std::fflush(stderr);
}

void ProgressLine::done() {
  if (tty_ && shown_) std::fprintf(stderr, "\n");
  shown_ = false;
}

}  // namespace granstudy::cli
