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

}  // namespace semex::perception
