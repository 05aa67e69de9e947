// libFuzzer harness: semex::fuzz::G2o (fuzz/targets.hpp).
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  semex::fuzz::G2o(data, size);
  return 0;
}
