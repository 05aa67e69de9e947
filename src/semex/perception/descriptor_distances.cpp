#include "semex/perception/descriptor_distances.hpp"

#include <Eigen/Core>
#include <algorithm>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define SEMEX_HAVE_AVX2_KERNEL 1
#else
#define SEMEX_HAVE_AVX2_KERNEL 0
#endif

namespace semex::perception {
namespace {

using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

std::vector<float> RowSquaredNorms(const float* x, int n, int dim) {
  std::vector<float> norms(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    float s = 0.f;
    for (int k = 0; k < dim; ++k) s += x[i * dim + k] * x[i * dim + k];
    norms[static_cast<size_t>(i)] = s;
  }
  return norms;
}

// D = |a|^2 + |b|^2 - 2 a.b from the squared norms and the dot products already in `out`.
void DotsToDistances(const std::vector<float>& an, const std::vector<float>& bn, std::vector<float>* out) {
  const int na = static_cast<int>(an.size()), nb = static_cast<int>(bn.size());
  for (int i = 0; i < na; ++i) {
    float* row = out->data() + static_cast<size_t>(i) * static_cast<size_t>(nb);
    for (int j = 0; j < nb; ++j) row[j] = an[static_cast<size_t>(i)] + bn[static_cast<size_t>(j)] - 2.0f * row[j];
  }
}

#if SEMEX_HAVE_AVX2_KERNEL
// The AVX2 + FMA kernel. It is written with intrinsics in functions that carry their own
// target attribute, not as Eigen compiled with -mavx2 in a file of its own: Eigen's templates
// would then be instantiated twice under one name with different instructions, and the linker
// keeps one of them for both (either the baseline build runs AVX2 code or the fast path runs
// SSE2). Blocks of 3 rows of `a` by 4 rows of `b`: 12 accumulators, 3 + 1 loads in flight, the
// 16 vector registers.

__attribute__((target("avx2,fma"))) inline __m128 Sum4(__m256 w, __m256 x, __m256 y, __m256 z) {
  const __m256 s = _mm256_hadd_ps(_mm256_hadd_ps(w, x), _mm256_hadd_ps(y, z));
  return _mm_add_ps(_mm256_castps256_ps128(s), _mm256_extractf128_ps(s, 1));
}

__attribute__((target("avx2,fma"))) inline float Sum1(__m256 v) {
  const __m128 h = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  const __m128 q = _mm_add_ps(h, _mm_movehl_ps(h, h));
  return _mm_cvtss_f32(_mm_add_ss(q, _mm_shuffle_ps(q, q, 1)));
}

__attribute__((target("avx2,fma"))) float Dot(const float* x, const float* y, int dim) {
  __m256 acc = _mm256_setzero_ps();
  for (int k = 0; k < dim; k += 8) acc = _mm256_fmadd_ps(_mm256_loadu_ps(x + k), _mm256_loadu_ps(y + k), acc);
  return Sum1(acc);
}

__attribute__((target("avx2,fma"))) float SquaredDistanceAvx2(const float* x, const float* y, int dim) {
  __m256 acc = _mm256_setzero_ps();
  for (int k = 0; k < dim; k += 8) {
    const __m256 d = _mm256_sub_ps(_mm256_loadu_ps(x + k), _mm256_loadu_ps(y + k));
    acc = _mm256_fmadd_ps(d, d, acc);
  }
  return Sum1(acc);
}

__attribute__((target("avx2,fma"))) void DotsAvx2(const float* a, int na, const float* b, int nb, int dim, float* out) {
  constexpr int kRows = 3, kCols = 4;
  const size_t stride = static_cast<size_t>(nb);
  int i = 0;
  for (; i + kRows <= na; i += kRows) {
    const float* ar[kRows];
    float* o[kRows];
    for (int r = 0; r < kRows; ++r) {
      ar[r] = a + static_cast<size_t>(i + r) * dim;
      o[r] = out + static_cast<size_t>(i + r) * stride;
    }
    int j = 0;
    for (; j + kCols <= nb; j += kCols) {
      __m256 c[kRows][kCols];
      for (auto& row : c) {
        for (__m256& x : row) x = _mm256_setzero_ps();
      }
      for (int k = 0; k < dim; k += 8) {
        __m256 x[kRows];
        for (int r = 0; r < kRows; ++r) x[r] = _mm256_loadu_ps(ar[r] + k);
        for (int q = 0; q < kCols; ++q) {
          const __m256 y = _mm256_loadu_ps(b + static_cast<size_t>(j + q) * dim + k);
          for (int r = 0; r < kRows; ++r) c[r][q] = _mm256_fmadd_ps(x[r], y, c[r][q]);
        }
      }
      for (int r = 0; r < kRows; ++r) _mm_storeu_ps(o[r] + j, Sum4(c[r][0], c[r][1], c[r][2], c[r][3]));
    }
    for (; j < nb; ++j) {
      for (int r = 0; r < kRows; ++r) o[r][j] = Dot(ar[r], b + static_cast<size_t>(j) * dim, dim);
    }
  }
  for (; i < na; ++i) {
    const float* ai = a + static_cast<size_t>(i) * dim;
    float* oi = out + static_cast<size_t>(i) * stride;
    for (int j = 0; j < nb; ++j) oi[j] = Dot(ai, b + static_cast<size_t>(j) * dim, dim);
  }
}

std::vector<float> RowSquaredNormsAvx2(const float* x, int n, int dim) {
  std::vector<float> norms(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) norms[static_cast<size_t>(i)] = Dot(x + static_cast<size_t>(i) * dim, x + static_cast<size_t>(i) * dim, dim);
  return norms;
}

bool CpuHasAvx2Fma() {
  // GCC's check includes the operating system's support for the YMM registers (XCR0).
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#endif

}  // namespace

bool SquaredDistancesUseAvx2(int dim) {
#if SEMEX_HAVE_AVX2_KERNEL
  return dim > 0 && dim % 8 == 0 && CpuHasAvx2Fma();
#else
  (void)dim;
  return false;
#endif
}

float SquaredDistance(const float* a, const float* b, int dim) {
#if SEMEX_HAVE_AVX2_KERNEL
  if (SquaredDistancesUseAvx2(dim)) return SquaredDistanceAvx2(a, b, dim);
#endif
  float s = 0.f;
  for (int k = 0; k < dim; ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return s;
}

void SquaredDistancesPortable(const float* a, int na, const float* b, int nb, int dim, std::vector<float>* out) {
  out->assign(static_cast<size_t>(na) * static_cast<size_t>(nb), 0.f);
  if (na == 0 || nb == 0) return;
  const Eigen::Map<const Rows> A(a, na, dim), B(b, nb, dim);
  Eigen::Map<Rows> D(out->data(), na, nb);
  D.noalias() = A * B.transpose();
  DotsToDistances(RowSquaredNorms(a, na, dim), RowSquaredNorms(b, nb, dim), out);
}

void SquaredDistances(const float* a, int na, const float* b, int nb, int dim, std::vector<float>* out) {
#if SEMEX_HAVE_AVX2_KERNEL
  if (SquaredDistancesUseAvx2(dim)) {
    out->assign(static_cast<size_t>(na) * static_cast<size_t>(nb), 0.f);
    if (na == 0 || nb == 0) return;
    DotsAvx2(a, na, b, nb, dim, out->data());
    DotsToDistances(RowSquaredNormsAvx2(a, na, dim), RowSquaredNormsAvx2(b, nb, dim), out);
    return;
  }
#endif
  SquaredDistancesPortable(a, na, b, nb, dim, out);
}

}  // namespace semex::perception
