// The divergence guard's test of one vector (Simulator, docs/engine.md "Errors"):
// every element within [-bound, bound], so NaN (which fails every comparison)
// fails, and Inf fails unless the bound is infinite.
#pragma once

#include <cmath>
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace aidrive {

/// Is every one of the n elements of v within [-bound, bound]? Branch-free: the
/// comparisons of all elements are and-ed and tested once at the end (a run
/// checks every output and state at every hit, and almost never fails), two
/// elements per SSE2 comparison where the ISA has it.
inline bool within_bound(const double* v, std::ptrdiff_t n, double bound) {
  std::ptrdiff_t i = 0;
  bool ok = true;
#if defined(__SSE2__)
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  const __m128d b = _mm_set1_pd(bound);
  __m128d all = _mm_castsi128_pd(_mm_set1_epi64x(-1));
  for (; i + 4 <= n; i += 4) {
    const __m128d x0 = _mm_and_pd(_mm_loadu_pd(v + i), abs_mask);
    const __m128d x1 = _mm_and_pd(_mm_loadu_pd(v + i + 2), abs_mask);
    all = _mm_and_pd(all, _mm_and_pd(_mm_cmple_pd(x0, b), _mm_cmple_pd(x1, b)));
  }
  if (i + 2 <= n) {
    all = _mm_and_pd(all, _mm_cmple_pd(_mm_and_pd(_mm_loadu_pd(v + i), abs_mask), b));
    i += 2;
  }
  ok = _mm_movemask_pd(all) == 3;
#endif
  for (; i < n; ++i) ok &= std::abs(v[i]) <= bound;
  return ok;
}

/// The first element of v outside [-bound, bound] (0 if none), for the message.
inline std::ptrdiff_t first_outside_bound(const double* v, std::ptrdiff_t n, double bound) {
  for (std::ptrdiff_t i = 0; i < n; ++i)
    if (!(std::abs(v[i]) <= bound)) return i;
  return 0;
}

}  // namespace aidrive
