#include "semex/perception/descriptor_distances.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <stdexcept>
#include <string>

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

// Offers distance `x` of index `j` to a list of at most k in increasing order: an equal
// distance goes after those already kept, so ties go to the lower index as the indices come
// in increasing order.
inline void Keep(float* kd, int* ki, int* count, int k, float x, int j) {
  if (*count == k && !(x < kd[k - 1])) return;
  int p = *count < k ? (*count)++ : k - 1;
  for (; p > 0 && kd[p - 1] > x; --p) {
    kd[p] = kd[p - 1];
    ki[p] = ki[p - 1];
  }
  kd[p] = x;
  ki[p] = j;
}

void Reset(NearestLists* l, int n, int k) {
  l->k = k;
  l->distance.assign(static_cast<size_t>(n) * static_cast<size_t>(k), 0.f);
  l->index.assign(static_cast<size_t>(n) * static_cast<size_t>(k), -1);
  l->count.assign(static_cast<size_t>(n), 0);
}

// Entry (i, j) offered to row i's list and, with `cols`, to column j's.
inline void Offer(const float* row, int i, int j, int k, float* rd, int* ri, int* rc, NearestLists* cols) {
  const float x = std::max(0.f, row[j]);
  Keep(rd, ri, rc, k, x, j);
  if (cols) {
    const size_t c = static_cast<size_t>(j) * static_cast<size_t>(k);
    Keep(&cols->distance[c], &cols->index[c], &cols->count[static_cast<size_t>(j)], k, x, i);
  }
}

// Rows from `i0` on, one entry at a time.
void KNearestRows(const float* d, int i0, int na, int nb, int k, NearestLists* rows, NearestLists* cols) {
  for (int i = i0; i < na; ++i) {
    const size_t r = static_cast<size_t>(i) * static_cast<size_t>(k);
    const float* row = d + static_cast<size_t>(i) * static_cast<size_t>(nb);
    for (int j = 0; j < nb; ++j) Offer(row, i, j, k, &rows->distance[r], &rows->index[r], &rows->count[static_cast<size_t>(i)], cols);
  }
}

#if SEMEX_HAVE_AVX2_KERNEL
// From row k on every column's list is full, and its k-th distance (`col_kth`) only falls:
// an entry that beats neither that nor its row's k-th at the start of a block of 8 beats
// neither when its turn comes, so only the block's candidates are offered, in order.
__attribute__((target("avx2,fma"))) void KNearestRowsAvx2(const float* d, int i0, int na, int nb, int k, NearestLists* rows,
                                                           NearestLists* cols) {
  std::vector<float> col_kth(cols ? static_cast<size_t>(nb) : 0);
  for (int j = 0; cols && j < nb; ++j) col_kth[static_cast<size_t>(j)] = cols->distance[static_cast<size_t>(j) * k + (k - 1)];
  const __m256 zero = _mm256_setzero_ps();
  for (int i = i0; i < na; ++i) {
    const size_t r = static_cast<size_t>(i) * static_cast<size_t>(k);
    float* rd = &rows->distance[r];
    int* ri = &rows->index[r];
    int* rc = &rows->count[static_cast<size_t>(i)];
    const float* row = d + static_cast<size_t>(i) * static_cast<size_t>(nb);
    auto offer = [&](int j) {
      Offer(row, i, j, k, rd, ri, rc, cols);
      if (cols) col_kth[static_cast<size_t>(j)] = cols->distance[static_cast<size_t>(j) * k + (k - 1)];
    };
    int j = 0;
    for (; j < nb && *rc < k; ++j) offer(j);
    for (; j + 8 <= nb; j += 8) {
      // max(x, 0) gives 0 for -0 and NaN, as std::max(0.f, x) does.
      const __m256 x = _mm256_max_ps(_mm256_loadu_ps(row + j), zero);
      __m256 hit = _mm256_cmp_ps(x, _mm256_set1_ps(rd[k - 1]), _CMP_LT_OQ);
      if (cols) hit = _mm256_or_ps(hit, _mm256_cmp_ps(x, _mm256_loadu_ps(&col_kth[static_cast<size_t>(j)]), _CMP_LT_OQ));
      for (unsigned m = static_cast<unsigned>(_mm256_movemask_ps(hit)); m != 0; m &= m - 1) offer(j + __builtin_ctz(m));
    }
    for (; j < nb; ++j) offer(j);
  }
}
#endif

// Checks the arguments and empties the lists for `na` rows and `nb` columns.
void StartKNearest(const std::vector<float>& d, int na, int nb, int k, NearestLists* rows, NearestLists* cols) {
  if (k < 1) throw std::invalid_argument("nearest descriptors: k must be at least 1, not " + std::to_string(k));
  if (na < 0 || nb < 0 || d.size() < static_cast<size_t>(na) * static_cast<size_t>(nb)) {
    throw std::invalid_argument("nearest descriptors: " + std::to_string(d.size()) + " distances for a " + std::to_string(na) + " x " +
                                std::to_string(nb) + " matrix");
  }
  Reset(rows, na, k);
  if (cols) Reset(cols, nb, k);
}

}  // namespace

void KNearestPortable(const std::vector<float>& d, int na, int nb, int k, NearestLists* rows, NearestLists* cols) {
  StartKNearest(d, na, nb, k, rows, cols);
  KNearestRows(d.data(), 0, na, nb, k, rows, cols);
}

void KNearest(const std::vector<float>& d, int na, int nb, int k, NearestLists* rows, NearestLists* cols) {
  StartKNearest(d, na, nb, k, rows, cols);
  int scanned = 0;  // rows done on the vector path
#if SEMEX_HAVE_AVX2_KERNEL
  if (CpuHasAvx2Fma() && na > k) {
    // The first k rows fill every column's list.
    KNearestRows(d.data(), 0, k, nb, k, rows, cols);
    KNearestRowsAvx2(d.data(), k, na, nb, k, rows, cols);
    scanned = na;
  }
#endif
  KNearestRows(d.data(), scanned, na, nb, k, rows, cols);
}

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
