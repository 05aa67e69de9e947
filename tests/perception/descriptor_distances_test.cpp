#include "semex/perception/descriptor_distances.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace semex::perception {
namespace {

// Whole-number descriptors in [0, 255], as OpenCV's SIFT gives.
std::vector<float> SiftLike(int rows, int dim, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(0, 255);
  std::vector<float> d(static_cast<size_t>(rows) * static_cast<size_t>(dim));
  for (float& x : d) x = static_cast<float>(value(rng) * value(rng) / 255);  // skewed to small values
  return d;
}

std::vector<float> Naive(const std::vector<float>& a, int na, const std::vector<float>& b, int nb, int dim) {
  std::vector<float> d(static_cast<size_t>(na) * static_cast<size_t>(nb));
  for (int i = 0; i < na; ++i) {
    for (int j = 0; j < nb; ++j) {
      double s = 0.0;
      for (int k = 0; k < dim; ++k) {
        const double e = a[static_cast<size_t>(i * dim + k)] - b[static_cast<size_t>(j * dim + k)];
        s += e * e;
      }
      d[static_cast<size_t>(i * nb + j)] = static_cast<float>(s);
    }
  }
  return d;
}

// Every size of the 3 x 4 blocks and their remainders, SIFT's 128 floats and a dimension the
// vector path does not take: both paths give the exact distances.
TEST(SquaredDistances, AreExactForWholeNumberDescriptorsOnEveryPath) {
  for (const int dim : {128, 64, 12}) {
    for (const auto& [na, nb] : {std::pair<int, int>{1, 1}, {2, 3}, {3, 4}, {7, 5}, {13, 22}, {61, 40}}) {
      const std::vector<float> a = SiftLike(na, dim, 1u + static_cast<std::uint32_t>(na)), b = SiftLike(nb, dim, 99u + static_cast<std::uint32_t>(nb));
      const std::vector<float> truth = Naive(a, na, b, nb, dim);
      std::vector<float> fast, portable;
      SquaredDistances(a.data(), na, b.data(), nb, dim, &fast);
      SquaredDistancesPortable(a.data(), na, b.data(), nb, dim, &portable);
      ASSERT_EQ(fast.size(), truth.size());
      ASSERT_EQ(portable.size(), truth.size());
      for (size_t k = 0; k < truth.size(); ++k) {
        ASSERT_EQ(fast[k], truth[k]) << "dim " << dim << ", " << na << " x " << nb << ", entry " << k;
        ASSERT_EQ(portable[k], truth[k]) << "dim " << dim << ", " << na << " x " << nb << ", entry " << k;
      }
      for (int i = 0; i < na; ++i) {
        for (int j = 0; j < nb; ++j) {
          ASSERT_EQ(SquaredDistance(a.data() + i * dim, b.data() + j * dim, dim), truth[static_cast<size_t>(i * nb + j)]) << "dim " << dim;
        }
      }
    }
  }
}

TEST(SquaredDistances, EmptySetsGiveNoDistances) {
  const std::vector<float> a = SiftLike(3, 128, 5);
  std::vector<float> d{1.f, 2.f};
  SquaredDistances(a.data(), 3, nullptr, 0, 128, &d);
  EXPECT_TRUE(d.empty());
  SquaredDistances(nullptr, 0, a.data(), 3, 128, &d);
  EXPECT_TRUE(d.empty());
}

TEST(SquaredDistances, TheVectorPathIsTakenOnlyForRowsOfWholeVectors) {
  EXPECT_FALSE(SquaredDistancesUseAvx2(12));
  EXPECT_FALSE(SquaredDistancesUseAvx2(0));
  // Whether 128 takes it depends on the CPU; on one with AVX2 and FMA it must.
#if defined(__x86_64__) && defined(__GNUC__)
  EXPECT_EQ(SquaredDistancesUseAvx2(128), __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"));
#endif
}

// The k smallest of each row (by_rows) or column, by sorting (distance, index) pairs: ties to
// the lower index, negative entries as 0.
NearestLists SortedLists(const std::vector<float>& d, int na, int nb, int k, bool by_rows) {
  const int n = by_rows ? na : nb, m = by_rows ? nb : na;
  NearestLists l;
  l.k = k;
  l.distance.assign(static_cast<size_t>(n * k), 0.f);
  l.index.assign(static_cast<size_t>(n * k), -1);
  l.count.assign(static_cast<size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    std::vector<std::pair<float, int>> all;
    for (int j = 0; j < m; ++j) all.emplace_back(std::max(0.f, by_rows ? d[static_cast<size_t>(i * nb + j)] : d[static_cast<size_t>(j * nb + i)]), j);
    std::sort(all.begin(), all.end());
    l.count[static_cast<size_t>(i)] = std::min(k, m);
    for (int r = 0; r < std::min(k, m); ++r) {
      l.distance[static_cast<size_t>(i * k + r)] = all[static_cast<size_t>(r)].first;
      l.index[static_cast<size_t>(i * k + r)] = all[static_cast<size_t>(r)].second;
    }
  }
  return l;
}

void ExpectSameLists(const NearestLists& got, const NearestLists& want, const std::string& what) {
  EXPECT_EQ(got.k, want.k) << what;
  EXPECT_EQ(got.count, want.count) << what;
  EXPECT_EQ(got.index, want.index) << what;
  EXPECT_EQ(got.distance, want.distance) << what;
}

// Whole-number distances from a small range, so that most rows and columns hold ties, a few
// negative (rounding) entries, every size around k and the blocks of 8, one way and both: the
// lists of both paths are those of sorting.
TEST(KNearest, KeepsTheKSmallestOfEveryRowAndColumnWithTiesToTheLowerIndex) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> value(-2, 40);
  for (const int k : {1, 2, 3}) {
    for (const auto& [na, nb] : {std::pair<int, int>{1, 1}, {1, 9}, {2, 2}, {3, 7}, {4, 8}, {5, 17}, {12, 3}, {40, 33}, {64, 130}}) {
      std::vector<float> d(static_cast<size_t>(na * nb));
      for (float& x : d) x = static_cast<float>(value(rng));
      const std::string what = "k " + std::to_string(k) + ", " + std::to_string(na) + " x " + std::to_string(nb);
      for (const bool both : {false, true}) {
        NearestLists rows, cols, rows_p, cols_p;
        KNearest(d, na, nb, k, &rows, both ? &cols : nullptr);
        KNearestPortable(d, na, nb, k, &rows_p, both ? &cols_p : nullptr);
        ExpectSameLists(rows, SortedLists(d, na, nb, k, true), what + " rows");
        ExpectSameLists(rows_p, SortedLists(d, na, nb, k, true), what + " rows, portable");
        if (both) {
          ExpectSameLists(cols, SortedLists(d, na, nb, k, false), what + " columns");
          ExpectSameLists(cols_p, SortedLists(d, na, nb, k, false), what + " columns, portable");
        }
      }
    }
  }
}

TEST(KNearest, RefusesABadKOrTooFewDistances) {
  const std::vector<float> d(6, 1.f);
  NearestLists rows;
  EXPECT_THROW(KNearest(d, 2, 3, 0, &rows, nullptr), std::invalid_argument);
  EXPECT_THROW(KNearest(d, 3, 3, 1, &rows, nullptr), std::invalid_argument);
  EXPECT_THROW(KNearestPortable(d, 3, 3, 1, &rows, nullptr), std::invalid_argument);
  KNearest(d, 0, 3, 2, &rows, nullptr);
  EXPECT_TRUE(rows.count.empty());
}

}  // namespace
}  // namespace semex::perception
