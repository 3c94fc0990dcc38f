// Branch-free outward rounding: up(x) >= succ(x), down(x) <= pred(x) for finite |x| <= kFastBound
// in every IEEE rounding mode, since |x| 2^-52 + 2^-1074 is at least the gap to either neighbour.
// Applied to a computed + - × / sqrt (within one ulp in every mode) they bound the exact result, as
// the core's next_up/next_down do (proof: docs/sivia.md). Infinities, NaN and huge values must use
// the core. mul_fast/sqr_fast: products of non-negative intervals without the sign cases.
#pragma once

#include <cmath>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "setloc/interval.hpp"

namespace setloc::sivia {

// Magnitude up to which up()/down() are valid and their results stay finite.
inline constexpr double kFastBound = 0x1p1000;

inline double up(double x) { return x + (std::fabs(x) * 0x1p-52 + 0x1p-1074); }
inline double down(double x) { return x - (std::fabs(x) * 0x1p-52 + 0x1p-1074); }

// The same steps for x >= 0 (-0 included), in two dependent operations instead of four: for normal
// x in [2^e, 2^(e+1)) the exact x (1 ± 2^-52) is x ± x 2^-52, at least one gap (2^(e-52), or
// 2^(e-53) below a power of two) beyond x, and no mode rounds past the neighbour it passed; for
// zero and subnormals the 2^-1074 is the step. The caller must know the sign: a sum, product,
// square or square root of non-negative doubles is non-negative in every mode (the exact result
// is, and rounding is monotonic with 0 representable). Same range as up()/down().
inline double up_nonneg(double x) { return x * (1.0 + 0x1p-52) + 0x1p-1074; }
inline double down_nonneg(double x) { return x * (1.0 - 0x1p-52) - 0x1p-1074; }

// The correctly rounded square root, as std::sqrt gives it, without libm's errno path: since
// std::sqrt may set errno, GCC keeps calls to libm's sqrt in the fast steps, in some places in
// place of the instruction and elsewhere for negative arguments. A NaN argument or a negative
// one gives NaN. One instruction where SSE2 has it.
inline double sqrt_rn(double x) {
#if defined(__SSE2__)
  return _mm_cvtsd_f64(_mm_sqrt_sd(_mm_setzero_pd(), _mm_set_sd(x)));
#else
  return std::sqrt(x);
#endif
}

// Magnitude up to which sqr_bounds() is valid: its squares stay within kFastBound.
inline constexpr double kFastSqrBound = 0x1p500;

// Outward bounds of x² over x in [lo, hi] (lo <= hi, |lo|, |hi| <= kFastSqrBound): the square of
// the end nearer to 0, or 0 when the interval holds 0, and of the farther one. Beyond, a square
// may overflow and its steps with it: the core's sqr() holds there.
inline void sqr_bounds(double lo, double hi, double* sq_lo, double* sq_hi) {
  if (lo >= 0.0) {
    *sq_lo = down_nonneg(lo * lo);
    *sq_hi = up_nonneg(hi * hi);
  } else if (hi <= 0.0) {
    *sq_lo = down_nonneg(hi * hi);
    *sq_hi = up_nonneg(lo * lo);
  } else {
    *sq_lo = 0.0;
    *sq_hi = up_nonneg(lo * lo > hi * hi ? lo * lo : hi * hi);
  }
}

// Whether every bound of the intervals lies in [-limit, limit] (false for empty intervals).
inline bool within(double limit, const Interval& a) { return a.lo() >= -limit && a.hi() <= limit; }

inline Interval mul_fast(const Interval& a, const Interval& b) {
  if (a.lo() >= 0.0 && b.lo() >= 0.0)
    return {detail::next_down(a.lo() * b.lo()), detail::next_up(a.hi() * b.hi())};
  return a * b;
}

inline Interval sqr_fast(const Interval& a) {
  if (a.lo() >= 0.0) return {detail::next_down(a.lo() * a.lo()), detail::next_up(a.hi() * a.hi())};
  return sqr(a);
}

}  // namespace setloc::sivia
