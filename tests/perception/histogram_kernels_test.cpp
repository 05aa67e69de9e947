#include "semex/perception/histogram_kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "semex/geometry/random.hpp"

namespace semex::perception {
namespace {

// A non-negative histogram with about `fill` of its bins non-zero.
std::vector<float> RandomHistogram(int bins, double fill, Rng* rng) {
  std::vector<float> h(static_cast<size_t>(bins), 0.f);
  for (float& x : h) {
    if (rng->Uniform(0.0, 1.0) < fill) x = static_cast<float>(rng->Uniform(0.001, 0.2));
  }
  return h;
}

// The kernels' bases over every bin, as written in textbooks.
double DenseBase(const std::string& kernel, const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    const double x = a[k], y = b[k];
    if (kernel == "rbf") s += (x - y) * (x - y);
    else if (kernel == "chi2") s += x + y > 0 ? (x - y) * (x - y) / (x + y) : 0.0;
    else s += std::min(x, y);
  }
  return s;
}

TEST(HistogramKernels, SparseBasesEqualTheDenseFormulas) {
  Rng rng(11);
  const std::vector<float> a = RandomHistogram(700, 0.05, &rng);
  const SparseHistogram sa = Sparse(a);
  ASSERT_GT(sa.index.size(), 10u);
  for (const char* kernel : {"rbf", "chi2", "intersection"}) {
    for (int t = 0; t < 5; ++t) {
      const std::vector<float> b = RandomHistogram(700, 0.3, &rng);
      const double dense = DenseBase(kernel, a, b);
      EXPECT_NEAR(KernelBase(kernel, sa, b.data(), Totals(b)), dense, 1e-12 * std::max(1.0, dense)) << kernel;
    }
  }
}

TEST(HistogramKernels, AllSupportVectorsAtOnceAreKernelBaseToTheLastBit) {
  Rng rng(12);
  std::vector<std::vector<float>> svs;
  std::vector<DenseTotals> totals;
  for (int j = 0; j < 37; ++j) {  // an odd count: the vectorised loop's remainder is used too
    svs.push_back(RandomHistogram(700, j % 3 == 0 ? 0.02 : 0.4, &rng));
    totals.push_back(Totals(svs.back()));
  }
  const std::vector<float> bin_major = BinMajor(svs);
  ASSERT_EQ(bin_major.size(), 700u * 37u);
  EXPECT_EQ(bin_major[5 * 37 + 2], svs[2][5]);
  for (const char* kernel : {"rbf", "chi2", "intersection"}) {
    for (int t = 0; t < 4; ++t) {
      const SparseHistogram q = Sparse(RandomHistogram(700, t == 0 ? 0.0 : 0.06, &rng));
      std::vector<double> bases;
      KernelBases(kernel, q, bin_major, totals, &bases);
      ASSERT_EQ(bases.size(), svs.size());
      for (size_t j = 0; j < svs.size(); ++j) EXPECT_EQ(bases[j], KernelBase(kernel, q, svs[j].data(), totals[j])) << kernel << " sv " << j;
    }
  }
}

TEST(HistogramKernels, ABinBeyondTheSupportVectorsIsAnError) {
  Rng rng(13);
  const std::vector<std::vector<float>> svs = {RandomHistogram(50, 0.5, &rng), RandomHistogram(50, 0.5, &rng)};
  const std::vector<DenseTotals> totals = {Totals(svs[0]), Totals(svs[1])};
  SparseHistogram q;
  q.index = {3, 50};
  q.value = {0.1f, 0.2f};
  std::vector<double> bases;
  EXPECT_THROW(KernelBases("chi2", q, BinMajor(svs), totals, &bases), std::invalid_argument);
}

}  // namespace
}  // namespace semex::perception
