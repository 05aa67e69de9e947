#include "semex/perception/histogram_kernels.hpp"

#include <algorithm>
#include <stdexcept>

namespace semex::perception {

SparseHistogram Sparse(const std::vector<float>& h) {
  SparseHistogram s;
  for (size_t k = 0; k < h.size(); ++k) {
    if (h[k] != 0.f) {
      s.index.push_back(static_cast<int>(k));
      s.value.push_back(h[k]);
    }
  }
  return s;
}

DenseTotals Totals(const std::vector<float>& h) {
  DenseTotals t;
  for (const float x : h) {
    t.sum += x;
    t.squares += static_cast<double>(x) * x;
  }
  return t;
}

double KernelBase(const std::string& kernel, const SparseHistogram& a, const float* b, const DenseTotals& bt) {
  double s = 0.0;
  if (kernel == "rbf") {
    double b_sq_seen = 0.0;
    for (size_t i = 0; i < a.index.size(); ++i) {
      const double y = b[a.index[i]], d = a.value[i] - y;
      s += d * d;
      b_sq_seen += y * y;
    }
    s += std::max(0.0, bt.squares - b_sq_seen);
  } else if (kernel == "chi2") {
    double b_seen = 0.0;
    for (size_t i = 0; i < a.index.size(); ++i) {
      const double x = a.value[i], y = b[a.index[i]], d = x - y;
      s += d * d / (x + y);  // x > 0, y >= 0
      b_seen += y;
    }
    s += std::max(0.0, bt.sum - b_seen);
  } else {
    for (size_t i = 0; i < a.index.size(); ++i) s += std::min(static_cast<double>(a.value[i]), static_cast<double>(b[a.index[i]]));
  }
  return s;
}

std::vector<float> BinMajor(const std::vector<std::vector<float>>& rows) {
  const size_t n = rows.size(), dims = rows.empty() ? 0 : rows[0].size();
  std::vector<float> out(dims * n);
  for (size_t j = 0; j < n; ++j) {
    for (size_t k = 0; k < dims; ++k) out[k * n + j] = rows[j][k];
  }
  return out;
}

void KernelBases(const std::string& kernel, const SparseHistogram& a, const std::vector<float>& bin_major,
                 const std::vector<DenseTotals>& totals, std::vector<double>* out) {
  const size_t l = totals.size();
  if (!a.index.empty() && l > 0 && (static_cast<size_t>(a.index.back()) + 1) * l > bin_major.size()) {
    throw std::invalid_argument("KernelBases: a histogram bin beyond the support vectors' length");
  }
  std::vector<double>& s = *out;
  s.assign(l, 0.0);
  std::vector<double> seen(kernel == "intersection" ? 0 : l, 0.0);
  for (size_t i = 0; i < a.index.size(); ++i) {
    const float* row = &bin_major[static_cast<size_t>(a.index[i]) * l];
    const double x = a.value[i];
    if (kernel == "rbf") {
      for (size_t j = 0; j < l; ++j) {
        const double y = row[j], d = x - y;
        s[j] += d * d;
        seen[j] += y * y;
      }
    } else if (kernel == "chi2") {
      for (size_t j = 0; j < l; ++j) {
        const double y = row[j], d = x - y;
        s[j] += d * d / (x + y);
        seen[j] += y;
      }
    } else {
      for (size_t j = 0; j < l; ++j) s[j] += std::min(x, static_cast<double>(row[j]));
    }
  }
  if (kernel == "rbf") {
    for (size_t j = 0; j < l; ++j) s[j] += std::max(0.0, totals[j].squares - seen[j]);
  } else if (kernel == "chi2") {
    for (size_t j = 0; j < l; ++j) s[j] += std::max(0.0, totals[j].sum - seen[j]);
  }
}

}  // namespace semex::perception
