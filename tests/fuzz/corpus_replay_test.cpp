// Every file of the fuzzing corpus (tests/fuzz/corpus/<target>/: the seeds the fuzzers start
// from and every input a fuzzer found crashing, kept once fixed) replayed through its target
// in the normal build: each must end normally or with semex::Error, the clear error of a bad
// file. Any other exception names the file; a crash fails the test binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/targets.hpp"

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> CorpusFiles(const std::string& target) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(SEMEX_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / target;
  if (!fs::is_directory(dir)) return files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class CorpusReplay : public ::testing::TestWithParam<semex::fuzz::Target> {};

TEST_P(CorpusReplay, EveryInputEndsNormallyOrWithAClearError) {
  const semex::fuzz::Target& target = GetParam();
  const std::vector<fs::path> files = CorpusFiles(target.name);
  ASSERT_FALSE(files.empty()) << "no corpus for " << target.name << " (tests/fuzz/corpus/" << target.name << "/)";
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    try {
      target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzz, CorpusReplay, ::testing::ValuesIn(semex::fuzz::Targets()),
                         [](const ::testing::TestParamInfo<semex::fuzz::Target>& p) { return std::string(p.param.name); });

}  // namespace
