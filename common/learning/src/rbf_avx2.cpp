// The RBF kernel values of one sample against every support vector, for CPUs with AVX2 and
// FMA (chosen at run time, svm.cpp). Plain loops and intrinsics only, no templates shared
// with the rest of the program, so that nothing compiled for AVX2 here can be picked by the
// linker for a generic caller. exp is glibc's vector exp (libmvec).

#include <immintrin.h>

#include <cstddef>

// glibc libmvec's AVX2 exp, by its vector-ABI name.
// NOLINTNEXTLINE(bugprone-reserved-identifier,readability-identifier-naming)
extern "C" __m256d _ZGVdN4v_exp(__m256d);

namespace teleop::learning::detail {

/// out[i] = exp(-gamma |x - s_i|²) for the L support vectors stored column by column in
/// sv_t (d × L row-major: sv_t[j L + i] is feature j of vector i), with sq[i] = |s_i|².
/// `out` has room for L rounded up to a multiple of 4.
void rbf_avx2(const double* sv_t, const double* sq, const double* x, std::size_t l, std::size_t d,
              double gamma, double* out) {
  double xx = 0.0;
  for (std::size_t j = 0; j < d; ++j) xx += x[j] * x[j];
  const std::size_t l4 = l & ~std::size_t{3};
  const __m256d two = _mm256_set1_pd(2.0), neg_g = _mm256_set1_pd(-gamma), vxx = _mm256_set1_pd(xx),
                zero = _mm256_setzero_pd();
  for (std::size_t i = 0; i < l4; i += 4) {
    __m256d dot = _mm256_setzero_pd();
    for (std::size_t j = 0; j < d; ++j) {
      dot = _mm256_fmadd_pd(_mm256_loadu_pd(sv_t + j * l + i), _mm256_set1_pd(x[j]), dot);
    }
    // |x - s|² = |s|² + |x|² - 2 s·x, never below 0.
    __m256d d2 =
        _mm256_sub_pd(_mm256_add_pd(_mm256_loadu_pd(sq + i), vxx), _mm256_mul_pd(two, dot));
    d2 = _mm256_max_pd(d2, zero);
    _mm256_storeu_pd(out + i, _ZGVdN4v_exp(_mm256_mul_pd(neg_g, d2)));
  }
  if (l4 < l) {
    double lane[4] = {0, 0, 0, 0};
    for (std::size_t i = l4; i < l; ++i) {
      double dot = 0.0;
      for (std::size_t j = 0; j < d; ++j) dot += sv_t[j * l + i] * x[j];
      const double d2 = sq[i] + xx - 2.0 * dot;
      lane[i - l4] = -gamma * (d2 > 0.0 ? d2 : 0.0);
    }
    double res[4];
    _mm256_storeu_pd(res, _ZGVdN4v_exp(_mm256_loadu_pd(lane)));
    for (std::size_t i = l4; i < l; ++i) out[i] = res[i - l4];
  }
}

}  // namespace teleop::learning::detail
