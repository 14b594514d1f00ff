#include "wormtune/segment_batch.h"

#include <algorithm>
#include <cmath>

// The vector path needs x86-64 and glibc's libmvec with acos (glibc 2.35); CMake defines
// WORMTUNE_HAVE_LIBMVEC when it links one. Elsewhere the laws are evaluated one by one.
#if defined(WORMTUNE_HAVE_LIBMVEC) && defined(__x86_64__)
#define WORMTUNE_VECTOR_LAWS 1
#include <immintrin.h>

// glibc's AVX2 variants (x86_64 vector ABI, libmvec): four lanes, each as the scalar
// function to within 4 ulps. Declared with the target they are built for, so that no
// caller without AVX can pass them ymm arguments.
extern "C" {
__attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_cos(__m256d);
__attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_sin(__m256d);
__attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_log(__m256d);
__attribute__((target("avx2,fma"))) __m256d _ZGVdN4v_acos(__m256d);
}
#endif

namespace wormtune {

namespace {

#ifdef WORMTUNE_VECTOR_LAWS
// Four lengths at once: the sincos, log and acos of SegmentLaw::jets in vector calls, the
// rest lane by lane in the same arithmetic as the scalar law.
__attribute__((target("avx2,fma"))) void jets4(const SegmentLaw& law, const double* l, SegmentLaw::Jets* out) {
  alignas(32) double arg[4], ratio[4], c[4], s[4], log_c[4], phi[4];
  for (int i = 0; i < 4; ++i) {
    arg[i] = law.arg(l[i]);
    ratio[i] = l[i] / (2.0 * law.l0);
  }
  const __m256d a = _mm256_load_pd(arg);
  const __m256d cos_a = _ZGVdN4v_cos(a);
  _mm256_store_pd(c, cos_a);
  _mm256_store_pd(s, _ZGVdN4v_sin(a));
  _mm256_store_pd(log_c, _ZGVdN4v_log(cos_a));
  _mm256_store_pd(phi, _ZGVdN4v_acos(_mm256_load_pd(ratio)));
  for (int i = 0; i < 4; ++i) out[i] = law.jets_from(l[i], c[i], s[i], log_c[i], phi[i]);
}
#endif

}  // namespace

bool vector_laws_available() {
#ifdef WORMTUNE_VECTOR_LAWS
  static const bool available = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return available;
#else
  return false;
#endif
}

void jets_at(const SegmentLaw& law, std::span<const double> l, std::span<SegmentLaw::Jets> out, bool vector) {
  const std::size_t n = std::min(l.size(), out.size());
#ifdef WORMTUNE_VECTOR_LAWS
  if (vector && vector_laws_available()) {
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) jets4(law, l.data() + i, out.data() + i);
    if (i < n) {  // the last few, padded with the rest length (lanes are independent)
      double tail[4] = {law.l0, law.l0, law.l0, law.l0};
      SegmentLaw::Jets tail_out[4];
      std::copy(l.begin() + static_cast<std::ptrdiff_t>(i), l.begin() + static_cast<std::ptrdiff_t>(n), tail);
      jets4(law, tail, tail_out);
      std::copy(tail_out, tail_out + (n - i), out.begin() + static_cast<std::ptrdiff_t>(i));
    }
    return;
  }
#else
  (void)vector;
#endif
  for (std::size_t i = 0; i < n; ++i) out[i] = law.jets(l[i]);
}

}  // namespace wormtune
