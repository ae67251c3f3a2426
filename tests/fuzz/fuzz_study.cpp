// Fuzz target: a study file's text. Anything but a StudyError naming the
// problem (a crash, a hang, another exception) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)granstudy::study::study_from_text(text, "fuzz.json", "/nonexistent-fuzz-dir");
  } catch (const granstudy::study::StudyError&) {
  }
  return 0;
}
