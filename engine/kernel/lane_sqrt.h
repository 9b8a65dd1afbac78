#pragma once
// Square roots of a lane array for the vectorized loops (beam chunk, drift): std::sqrt keeps a
// libm call for errno that blocks vectorization, and the packed instruction is correctly
// rounded, so it gives the bits of std::sqrt.
#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace brisance {

/// In-place square roots of x[0, count).
[[gnu::always_inline]] inline void square_roots(double* x, int count) {
#if defined(__SSE2__)
  int c = 0;
  for (; c + 2 <= count; c += 2) _mm_storeu_pd(x + c, _mm_sqrt_pd(_mm_loadu_pd(x + c)));
  if (c < count) x[c] = _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(x[c])));
#else
  for (int c = 0; c < count; ++c) x[c] = std::sqrt(x[c]);
#endif
}

}  // namespace brisance
