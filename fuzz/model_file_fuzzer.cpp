// libFuzzer harness: semex::fuzz::ModelFile (fuzz/targets.hpp).
#include "fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  semex::fuzz::ModelFile(data, size);
  return 0;
}
