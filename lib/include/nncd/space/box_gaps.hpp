#pragma once
// The gaps from a point to an axis-aligned box, max(lo - q, q - hi, 0) per
// coordinate, two coordinates at a time. Trees bound every child's box this
// way (kd_tree's tight boxes, on every space with an SO(3) atom), and the
// compiler turns the scalar max(gap, 0) into a branch that skips the square:
// which side of a box q lies on is a coin toss, so that branch is mispredicted
// about half the time (SE(3) k-NN spent half its time in its box bounds).
// SSE2 is in every x86-64 (Debian's baseline); elsewhere the scalar loop.
//
// For finite q and boxes with lo <= hi, each gap is the scalar formula's up
// to the sign of a zero (a max is exact), so its square is the same double;
// callers sum the squares in coordinate order, so every bound is the scalar
// loop's, bit for bit, and trees visit and count exactly the same
// (tests/test_space.cpp checks the gaps; ci/bench-compare the counts).

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace nncd::box_gaps {

/// gap[i] = max(lo[i] - s q[i], s q[i] - hi[i], 0) for i in [0, n), s = +1
/// or -1 (the gaps of -q: SO(3)'s double cover).
/// Always inlined: it runs per child box, and as a call it cost 2-5% of an
/// SE(3) query.
template <int Sign = 1>
[[gnu::always_inline]] inline void gaps(const double* q, const double* lo, const double* hi, int n, double* gap) {
  static_assert(Sign == 1 || Sign == -1);
  int i = 0;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  for (; i + 2 <= n; i += 2) {
    __m128d x = _mm_loadu_pd(q + i);
    if constexpr (Sign < 0) x = _mm_xor_pd(x, _mm_set1_pd(-0.0));  // -q exactly: the sign bit flipped
    const __m128d below = _mm_sub_pd(_mm_loadu_pd(lo + i), x);
    const __m128d above = _mm_sub_pd(x, _mm_loadu_pd(hi + i));
    _mm_storeu_pd(gap + i, _mm_max_pd(_mm_max_pd(below, above), zero));
  }
#endif
  for (; i < n; ++i) {
    const double x = Sign * q[i];
    gap[i] = std::max(std::max(lo[i] - x, x - hi[i]), 0.0);
  }
}

}  // namespace nncd::box_gaps
