#pragma once
// Squared Euclidean distances between every row of one float descriptor set and every row of
// another: the inner loop of all descriptor matching (loop detection's image similarity and
// localization's verification, docs/localization.md).
//
// D(i, j) = |a_i|^2 + |b_j|^2 - 2 a_i . b_j. OpenCV's SIFT descriptors hold whole numbers,
// so every partial sum is an integer below 2^24 and exact in float whatever the order of
// summation: the distances are exact, and the same on every code path below.

#include <vector>

namespace semex::perception {

/// All squared distances, `out` row-major `na` x `nb` (resized). `a` and `b` are row-major
/// with `dim` floats per row. Uses AVX2 + FMA when the CPU has them (checked at run time:
/// the library itself is built for the baseline x86-64 that Debian targets), else Eigen.
void SquaredDistances(const float* a, int na, const float* b, int nb, int dim, std::vector<float>* out);

/// One squared distance, on the same paths (for matching a few descriptors at a time).
float SquaredDistance(const float* a, const float* b, int dim);

/// The same on the portable path only (for tests and for comparison).
void SquaredDistancesPortable(const float* a, int na, const float* b, int nb, int dim, std::vector<float>* out);

/// Whether SquaredDistances takes the AVX2 + FMA path on this CPU for rows of `dim` floats.
bool SquaredDistancesUseAvx2(int dim);

/// The k smallest distances of each row (or column) of a distance matrix, in increasing
/// order: list `i` is `distance[i * k ...]` and `index[i * k ...]`, `count[i]` long
/// (min(k, the other side's size)). Equal distances go to the lower index, as in OpenCV's
/// brute-force matcher.
struct NearestLists {
  int k = 0;
  std::vector<float> distance;
  std::vector<int> index;
  std::vector<int> count;
};

/// The k nearest columns of every row of the row-major `na` x `nb` matrix `d` into `rows`
/// and, when `cols` is given, the k nearest rows of every column into `cols`, in one pass over
/// `d`. Negative entries (rounding in |a|^2 + |b|^2 - 2 a.b) count as 0. Most entries beat
/// neither their row's nor their column's k-th distance so far, and the vector path (AVX2
/// when the CPU has it) tests 8 at a time against both; the lists are the same on every path.
/// Throws std::invalid_argument for k < 1 or a matrix smaller than na x nb.
void KNearest(const std::vector<float>& d, int na, int nb, int k, NearestLists* rows, NearestLists* cols);

/// The same on the one-at-a-time path only (for tests and for comparison).
void KNearestPortable(const std::vector<float>& d, int na, int nb, int k, NearestLists* rows, NearestLists* cols);

}  // namespace semex::perception
