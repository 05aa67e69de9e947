#pragma once
// Eigen-aware assertions that print both sides (after manif's gtest_eigen_utils).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>

namespace semex::testing {

template <typename A, typename B>
::testing::AssertionResult EigenNear(const char* a_expr, const char* b_expr, const char*, const A& a, const B& b,
                                     double tol) {
  if (a.rows() == b.rows() && a.cols() == b.cols() && ((a - b).cwiseAbs().maxCoeff() <= tol)) {
    return ::testing::AssertionSuccess();
  }
  std::ostringstream os;
  os << a_expr << " =\n" << a << "\n" << b_expr << " =\n" << b << "\n(tolerance " << tol << ")";
  return ::testing::AssertionFailure() << os.str();
}

}  // namespace semex::testing

#define EXPECT_EIGEN_NEAR(a, b, tol) EXPECT_PRED_FORMAT3(::semex::testing::EigenNear, a, b, tol)

// Temporary directory for one test, removed afterwards.
#include <filesystem>
#include <cstdlib>
#include <random>
#include <string>
namespace semex::testing {
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("semex_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

/// A file of the shared datasets: $SEMEX_SHARED_DATA if set, else ../shared/data beside the repo.
inline std::string SharedData(const std::string& rel) {
  const char* env = std::getenv("SEMEX_SHARED_DATA");
  return std::string(env != nullptr && *env != 0 ? env : SEMEX_SHARED_DATA_DIR) + "/" + rel;
}
}  // namespace semex::testing

#define SKIP_IF_NO_SHARED(path) \
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "shared data not available: " << (path)
