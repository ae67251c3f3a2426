// A progress line on stderr: rewritten in place on a terminal, plain lines
// every `interval` seconds otherwise (logs, CI).
#pragma once

#include <chrono>
#include <string>

namespace granstudy::cli {

class ProgressLine {
 public:
  ProgressLine();
  void update(const std::string& text);  // rate-limited
  void done();                            // end the line on a terminal

 private:
  bool tty_;
  double interval_;
  std::chrono::steady_clock::time_point last_{};
  bool shown_ = false;
};

}  // namespace granstudy::cli
