#include "semex/io/files.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "semex/base/error.hpp"
#include "support/eigen_testing.hpp"

namespace semex::io {
namespace {

TEST(Files, AtomicWriteReplacesAndLeavesNoTemporary) {
  semex::testing::TempDir dir;
  WriteFileAtomic(dir / "f.txt", "first");
  WriteFileAtomic(dir / "f.txt", "second");
  std::ifstream in(dir / "f.txt");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "second");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.str())) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(Files, UnwritablePathIsAnError) {
  EXPECT_THROW(WriteFileAtomic("/nonexistent-dir/x/y.txt", "data"), Error);
}

}  // namespace
}  // namespace semex::io
