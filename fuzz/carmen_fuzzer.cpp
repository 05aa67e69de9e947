// libFuzzer harness: semex::fuzz::Carmen (fuzz/targets.hpp).
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  semex::fuzz::Carmen(data, size);
  return 0;
}
