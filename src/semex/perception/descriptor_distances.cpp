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

// D = |a|^2 + |b|^2 - 2 a.b from the dot products already in `out`.
void DotsToDistances(const float* a, int na, const float* b, int nb, int dim, std::vector<float>* out) {
  const std::vector<float> an = RowSquaredNorms(a, na, dim), bn = RowSquaredNorms(b, nb, dim);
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
  const size_t stride = static_cast<size_t>(nb);
  int i = 0;
  for (; i + 3 <= na; i += 3) {
    const float* a0 = a + static_cast<size_t>(i) * dim;
    const float* a1 = a0 + dim;
    const float* a2 = a1 + dim;
    float* o0 = out + static_cast<size_t>(i) * stride;
    float* o1 = o0 + stride;
    float* o2 = o1 + stride;
    int j = 0;
    for (; j + 4 <= nb; j += 4) {
      const float* b0 = b + static_cast<size_t>(j) * dim;
      const float* b1 = b0 + dim;
      const float* b2 = b1 + dim;
      const float* b3 = b2 + dim;
      __m256 c00 = _mm256_setzero_ps(), c01 = c00, c02 = c00, c03 = c00;
      __m256 c10 = c00, c11 = c00, c12 = c00, c13 = c00;
      __m256 c20 = c00, c21 = c00, c22 = c00, c23 = c00;
      for (int k = 0; k < dim; k += 8) {
        const __m256 x0 = _mm256_loadu_ps(a0 + k), x1 = _mm256_loadu_ps(a1 + k), x2 = _mm256_loadu_ps(a2 + k);
        __m256 y = _mm256_loadu_ps(b0 + k);
        c00 = _mm256_fmadd_ps(x0, y, c00);
        c10 = _mm256_fmadd_ps(x1, y, c10);
        c20 = _mm256_fmadd_ps(x2, y, c20);
        y = _mm256_loadu_ps(b1 + k);
        c01 = _mm256_fmadd_ps(x0, y, c01);
        c11 = _mm256_fmadd_ps(x1, y, c11);
        c21 = _mm256_fmadd_ps(x2, y, c21);
        y = _mm256_loadu_ps(b2 + k);
        c02 = _mm256_fmadd_ps(x0, y, c02);
        c12 = _mm256_fmadd_ps(x1, y, c12);
        c22 = _mm256_fmadd_ps(x2, y, c22);
        y = _mm256_loadu_ps(b3 + k);
        c03 = _mm256_fmadd_ps(x0, y, c03);
        c13 = _mm256_fmadd_ps(x1, y, c13);
        c23 = _mm256_fmadd_ps(x2, y, c23);
      }
      _mm_storeu_ps(o0 + j, Sum4(c00, c01, c02, c03));
      _mm_storeu_ps(o1 + j, Sum4(c10, c11, c12, c13));
      _mm_storeu_ps(o2 + j, Sum4(c20, c21, c22, c23));
    }
    for (; j < nb; ++j) {
      const float* bj = b + static_cast<size_t>(j) * dim;
      o0[j] = Dot(a0, bj, dim);
      o1[j] = Dot(a1, bj, dim);
      o2[j] = Dot(a2, bj, dim);
    }
  }
  for (; i < na; ++i) {
    const float* ai = a + static_cast<size_t>(i) * dim;
    float* oi = out + static_cast<size_t>(i) * stride;
    for (int j = 0; j < nb; ++j) oi[j] = Dot(ai, b + static_cast<size_t>(j) * dim, dim);
  }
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
  DotsToDistances(a, na, b, nb, dim, out);
}

void SquaredDistances(const float* a, int na, const float* b, int nb, int dim, std::vector<float>* out) {
#if SEMEX_HAVE_AVX2_KERNEL
  if (SquaredDistancesUseAvx2(dim)) {
    out->assign(static_cast<size_t>(na) * static_cast<size_t>(nb), 0.f);
    if (na == 0 || nb == 0) return;
    DotsAvx2(a, na, b, nb, dim, out->data());
    DotsToDistances(a, na, b, nb, dim, out);
    return;
  }
#endif
  SquaredDistancesPortable(a, na, b, nb, dim, out);
}

}  // namespace semex::perception
