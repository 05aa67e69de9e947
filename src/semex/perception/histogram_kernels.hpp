#pragma once
// The SVM kernels of the place classifier (docs/classifier.md) between a bag-of-words
// histogram and the support vectors, computed from the histogram's non-zero entries only.
//
// Each kernel is exp(-gamma * base) (rbf: base = squared Euclidean distance; chi2: base =
// chi-square distance) or the base itself (intersection). A query histogram of 7,000 bins has
// a few hundred non-zeros; where it is zero the chi2 term is the support vector's entry b and
// the rbf term b^2, which the support vector's totals give all at once, and the intersection
// term is zero. So the bases are exact and linear in the query's non-zeros.

#include <string>
#include <vector>

namespace semex::perception {

/// A histogram's non-zero entries, in increasing bin order.
struct SparseHistogram {
  std::vector<int> index;
  std::vector<float> value;
};

SparseHistogram Sparse(const std::vector<float>& h);

/// What the kernels need of a dense histogram's zero bins: its sum and sum of squares.
struct DenseTotals {
  double sum = 0.0, squares = 0.0;
};

DenseTotals Totals(const std::vector<float>& h);

/// The kernel's base (see above) between a sparse histogram `a` and a dense non-negative one
/// `b` with totals `bt`. `kernel` is "rbf", "chi2" or "intersection".
double KernelBase(const std::string& kernel, const SparseHistogram& a, const float* b, const DenseTotals& bt);

/// Dense histograms of equal length, stored bin by bin: entry k of histogram j at
/// [k * rows.size() + j].
std::vector<float> BinMajor(const std::vector<std::vector<float>>& rows);

/// KernelBase of `a` against every histogram of `bin_major` (BinMajor of them, with their
/// `totals`) at once, into `out` (one per histogram). Each histogram's terms are added in
/// KernelBase's order, so the results are KernelBase's to the last bit; but the layout reads
/// one contiguous run per non-zero of `a` instead of one scattered entry per histogram and
/// non-zero, and the loop over histograms vectorises. Throws std::invalid_argument when `a` has a bin
/// beyond the histograms' length.
void KernelBases(const std::string& kernel, const SparseHistogram& a, const std::vector<float>& bin_major,
                 const std::vector<DenseTotals>& totals, std::vector<double>* out);

}  // namespace semex::perception
