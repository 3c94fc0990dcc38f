// sin/cos and atan2 for the planar solvers' hot path (private, not installed).
// Inline so that the solvers interleave them; within a few ulp of libm
// (tests/planar/fast_trig_test.cpp measures it), libm itself outside the range.
// - sincos: a = k pi/2 + r by Cody-Waite with pi/2 in three parts (P1, P2 with
//   33 bits, so k P1, k P2 are exact for |k| < 2^20), |r| <= pi/4, then the
//   Taylor series of sin to r^17 and cos to r^18 (truncation < 1e-19).
// - atan2: t = min/max of |y|, |x| in [0, 1], c = the nearest i/16,
//   atan t = atan c + atan u with u = (t - c) / (1 + t c), |u| <= 1/32, and the
//   series of atan u to u^11 (truncation < 1e-19); then the octant.
// Constants from mpmath at 300 bits, printed as the nearest doubles.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

// The kernels are forced inline: they sit on the solvers' critical path, and a call would
// pass their results through memory (GCC stops inlining fast_sincos2 once a caller grows).
#if defined(__GNUC__)
#define SETLOC_HOT_INLINE [[gnu::always_inline]] inline
#else
#define SETLOC_HOT_INLINE inline
#endif

// The kernels take 4-lane vectors where three angles go at once; inlined,
// they never pass one through a call, so GCC's note that AVX vectors change
// the calling convention does not apply.
#if defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace setloc::planar::detail {

struct SinCos {
  double s;
  double c;
};

// The kernel on [-pi/4, pi/4] after reduction, for a double or a pair of
// them: the same operations in the same order, so both give the same bits.
template <class V>
struct SinCosOf {
  V s;
  V c;
};

// v + kRoundShift rounds v to the nearest integer in the low bits of the sum
// (|v| < 2^51; round-to-nearest mode and no excess precision, both checked by
// setloc/interval.hpp's build guards); subtracting it again gives the
// integer as a double.
inline constexpr double kRoundShift = 6755399441055744.0;  // 1.5 * 2^52

// a = k pi/2 + r, |r| <= pi/4 (Cody-Waite, pi/2 in three parts); *shifted
// holds k in its low bits.
template <class V>
SETLOC_HOT_INLINE V reduce_quarter_turns(V a, V* shifted) {
  constexpr double kTwoOverPi = 0.6366197723675814;
  constexpr double kP1 = 1.5707963267341256;
  constexpr double kP2 = 6.077100506303966e-11;
  constexpr double kP3 = 2.0222662487959506e-21;
  // The low bits of the shifted value are k mod 4, the quadrant.
  *shifted = a * kTwoOverPi + kRoundShift;
  const V k = *shifted - kRoundShift;
  return ((a - k * kP1) - k * kP2) - k * kP3;
}

template <class V>
SETLOC_HOT_INLINE SinCosOf<V> reduced_sincos(V a, V* shifted) {
  const V r = reduce_quarter_turns(a, shifted);
  const V z = r * r;
  const V z2 = z * z;
  const V z4 = z2 * z2;
  // sin r = r + r z (S1 + S2 z + ... + S8 z^7), S_n = (-1)^n / (2n+1)!
  const V sp = (-0.16666666666666666 + 0.008333333333333333 * z) +
               z2 * (-0.0001984126984126984 + 2.7557319223985893e-06 * z) +
               z4 * ((-2.505210838544172e-08 + 1.6059043836821613e-10 * z) +
                     z2 * (-7.647163731819816e-13 + 2.8114572543455206e-15 * z));
  // cos r = 1 - z/2 + z^2 (C2 + C3 z + ... + C9 z^7), C_n = (-1)^n / (2n)!
  const V cp = (0.041666666666666664 + -0.001388888888888889 * z) +
               z2 * (2.48015873015873e-05 + -2.755731922398589e-07 * z) +
               z4 * ((2.08767569878681e-09 + -1.1470745597729725e-11 * z) +
                     z2 * (4.779477332387385e-14 + -1.5619206968586225e-16 * z));
  return {r + r * z * sp, (1.0 - 0.5 * z) + z2 * cp};
}

inline constexpr double kReduceLimit = 1e5;  // |k| < 2^17

SETLOC_HOT_INLINE SinCos fast_sincos(double a) {
  if (!(std::fabs(a) <= kReduceLimit)) return {std::sin(a), std::cos(a)};
  if (a == 0.0) return {a, 1.0};  // keeps the sign of -0
  double shifted;
  const SinCosOf<double> p = reduced_sincos(a, &shifted);
  switch (std::bit_cast<std::int64_t>(shifted) & 3) {
    case 1:
      return {p.c, -p.s};
    case 2:
      return {-p.s, -p.c};
    case 3:
      return {-p.c, p.s};
    default:
      return {p.s, p.c};
  }
}

#if defined(__GNUC__)
// Vectors of the GCC/Clang vector extensions: two lanes fill an SSE2
// register, four an AVX register (two SSE2 registers in the baseline clone).
using Double2 = double __attribute__((vector_size(16)));
using Int2 = std::int64_t __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));
using Int4 = std::int64_t __attribute__((vector_size(32)));

// Lane-wise helpers by bit masks (a comparison of vectors gives 0 or -1 in
// each lane), which GCC and Clang both compile without branches.
template <class I>
SETLOC_HOT_INLINE I sign_mask() {
  return I{} + std::bit_cast<std::int64_t>(-0.0);
}

template <class D, class I>
SETLOC_HOT_INLINE D select(I mask, D a, D b) {  // mask ? a : b, lane by lane
  return std::bit_cast<D>((std::bit_cast<I>(a) & mask) | (std::bit_cast<I>(b) & ~mask));
}

template <class D, class I>
SETLOC_HOT_INLINE D abs_lanes(D a) {
  return std::bit_cast<D>(std::bit_cast<I>(a) & ~sign_mask<I>());
}

template <class D, class I>
SETLOC_HOT_INLINE D copysign_lanes(D magnitude, D sign) {
  const I s = sign_mask<I>();
  return std::bit_cast<D>((std::bit_cast<I>(magnitude) & ~s) | (std::bit_cast<I>(sign) & s));
}

// sin and cos of angles a in lanes, bit for bit fast_sincos of each lane,
// given |a| <= kReduceLimit in every lane. Quadrant q: swap sin and cos if q
// is odd, negate sin if q & 2, cos if (q + 1) & 2; masks without 64-bit
// compares (SSE4.1), zeros kept as is.
template <class D, class I>
SETLOC_HOT_INLINE SinCosOf<D> sincos_lanes(D a) {
  D shifted;
  const SinCosOf<D> p = reduced_sincos(a, &shifted);
  const I q = std::bit_cast<I>(shifted);
  const I swap = -(q & 1);
  const I s_sign = (q & 2) << 62;
  const I c_sign = ((q + 1) & 2) << 62;
  const I si = std::bit_cast<I>(p.s);
  const I ci = std::bit_cast<I>(p.c);
  const I zero = a == 0.0;
  const I ai = std::bit_cast<I>(a);
  const I s = ((((ci & swap) | (si & ~swap)) ^ s_sign) & ~zero) | (ai & zero);
  const I c = (((si & swap) | (ci & ~swap)) ^ c_sign) & ~zero;
  const I one = std::bit_cast<I>(D{} + 1.0) & zero;
  return {std::bit_cast<D>(s), std::bit_cast<D>(c | one)};
}
#endif

// sin and cos of two angles at once, bit for bit fast_sincos of each: the two
// lanes of an SSE2 register (plain code without the vector extensions).
SETLOC_HOT_INLINE void fast_sincos2(double a0, double a1, SinCos* out0, SinCos* out1) {
#if defined(__GNUC__)
  if (std::fabs(a0) <= kReduceLimit && std::fabs(a1) <= kReduceLimit) {
    const SinCosOf<Double2> p = sincos_lanes<Double2, Int2>(Double2{a0, a1});
    *out0 = {p.s[0], p.c[0]};
    *out1 = {p.s[1], p.c[1]};
    return;
  }
#endif
  *out0 = fast_sincos(a0);
  *out1 = fast_sincos(a1);
}

// tan r = r P(r^2) / Q(r^2) on |r| <= pi/4: the [4/4] Pade approximant of
// tan r / r in r^2 (Lambert's continued fraction; truncation < 9e-19
// relative, from mpmath at 200 bits; within 3 ulp in double, measured).
template <class V>
struct TanParts {
  V rp;  // r P(r^2)
  V q;   // Q(r^2)
};

template <class V>
SETLOC_HOT_INLINE TanParts<V> reduced_tan(V r) {
  const V z = r * r;
  const V z2 = z * z;
  const V p =
      (1.0 + -0.13725490196078433 * z) +
      z2 * ((0.00392156862745098 + -2.8729440494146376e-05 * z) + z2 * 2.901963686277412e-08);
  const V q =
      (1.0 + -0.47058823529411764 * z) +
      z2 * ((0.027450980392156862 + -0.00040221216691804925 * z) + z2 * 1.3058836588248353e-06);
  return {r * p, q};
}

// t clamped to [-limit, limit]: the infinite cotangent (a = 0, the robot on a
// line through two beacons) becomes +-limit.
SETLOC_HOT_INLINE double saturate_cot(double t, double limit) {
  return std::fabs(t) > limit ? std::copysign(limit, t) : t;  // NaN stays NaN
}

// cot a, saturated at +-limit; libm's cos / sin beyond kReduceLimit.
SETLOC_HOT_INLINE double fast_cot(double a, double limit) {
  if (!(std::fabs(a) <= kReduceLimit)) return saturate_cot(std::cos(a) / std::sin(a), limit);
  double shifted;
  const double r = reduce_quarter_turns(a, &shifted);
  const TanParts<double> t = reduced_tan(r);
  // cot(k pi/2 + r) = cot r for even k, -tan r for odd k.
  const bool odd = (std::bit_cast<std::int64_t>(shifted) & 1) != 0;
  return saturate_cot(odd ? -t.rp / t.q : t.q / t.rp, limit);
}

#if defined(__GNUC__)
// saturate_cot in lanes: fabs(t) > limit is t > limit or t < -limit, and
// copysign(limit, t) is then limit or -limit.
template <class D, class I>
SETLOC_HOT_INLINE D saturate_cot_lanes(D t, double limit) {
  const I above = t > limit;
  const I below = t < -limit;
  return select(above, D{} + limit, select(below, D{} - limit, t));
}

// fast_cot in lanes, given |a| <= kReduceLimit in every lane: one division.
template <class D, class I>
SETLOC_HOT_INLINE D cot_lanes(D a, double limit) {
  D shifted;
  const D r = reduce_quarter_turns(a, &shifted);
  const TanParts<D> t = reduced_tan(r);
  const I odd = -(std::bit_cast<I>(shifted) & 1);  // cot r for even k, -tan r for odd k
  return saturate_cot_lanes<D, I>(select(odd, -t.rp, t.q) / select(odd, t.q, t.rp), limit);
}
#endif

// cot of three angles at once, bit for bit fast_cot of each: lanes of one
// vector (two SSE2 registers, one AVX register), one division for the three.
SETLOC_HOT_INLINE void fast_cot3(double a0, double a1, double a2, double limit, double* t0,
                                 double* t1, double* t2) {
#if defined(__GNUC__)
  if (std::fabs(a0) <= kReduceLimit && std::fabs(a1) <= kReduceLimit &&
      std::fabs(a2) <= kReduceLimit) {
    const Double4 cot = cot_lanes<Double4, Int4>(Double4{a0, a1, a2, 0.0}, limit);
    *t0 = cot[0];
    *t1 = cot[1];
    *t2 = cot[2];
    return;
  }
#endif
  *t0 = fast_cot(a0, limit);
  *t1 = fast_cot(a1, limit);
  *t2 = fast_cot(a2, limit);
}

// atan(i / 16), i = 0..16; padded to 32 entries so that an index taken from
// the low 5 bits of any lane, even one that will be discarded, stays inside.
inline constexpr double kAtanOfSixteenths[32] = {
    0.0,
    0.06241880999595735,
    0.12435499454676144,
    0.18534794999569476,
    0.24497866312686414,
    0.3028848683749714,
    0.35877067027057225,
    0.4124104415973873,
    0.4636476090008061,
    0.5123894603107377,
    0.5585993153435624,
    0.6022873461349642,
    0.6435011087932844,
    0.6823165548747481,
    0.7188299996216245,
    0.7531512809621944,
    0.7853981633974483,
};

// The series of atan u - u, over u^3: u^2 (-1/3 + ...), |u| <= 1/32.
template <class D>
SETLOC_HOT_INLINE D atan_series(D w) {
  const D w2 = w * w;
  return (-0.3333333333333333 + 0.2 * w) +
         w2 * ((-0.14285714285714285 + 0.1111111111111111 * w) + w2 * -0.09090909090909091);
}

// The octant of atan2 (bit 0: steep, |y| > |x|; bit 1: x < 0): the angle is
// r, pi/2 - r, pi - r or pi/2 + r, each as (base_hi +- r) + base_lo, rounded once.
inline constexpr double kOctantBaseHi[4] = {0.0, 1.5707963267948966, 3.141592653589793,
                                            1.5707963267948966};
inline constexpr double kOctantBaseLo[4] = {0.0, 6.123233995736766e-17, 1.2246467991473532e-16,
                                            6.123233995736766e-17};
inline constexpr double kOctantSign[4] = {1.0, -1.0, -1.0, 1.0};

SETLOC_HOT_INLINE double fast_atan2(double y, double x) {
  const double ax = std::fabs(x);
  const double ay = std::fabs(y);
  // Both zero, an infinity or NaN (|x| + |y| is 0, infinite or NaN; also a
  // finite sum that overflows): libm, which knows their signed conventions.
  const double sum = ax + ay;
  if (!(sum > 0.0 && sum <= 1.7976931348623157e308)) return std::atan2(y, x);
  const double num = ay < ax ? ay : ax;
  const double den = ax < ay ? ay : ax;
  // min, max (minsd/maxsd) and the octant by table, not by branches: which
  // octant a bearing falls in is as good as random.
  const double t = num / den;
  // i = 16 t rounded to nearest by kRoundShift (as in the sincos reduction):
  // c stays in the FP registers, only the table index goes to an integer
  // register, off the critical path. Ties may round either way: both
  // neighbours leave |u| <= 1/32.
  const double shifted = t * 16.0 + kRoundShift;
  const double c = (shifted - kRoundShift) * 0.0625;
  const int i = static_cast<int>(std::bit_cast<std::int64_t>(shifted) & 31);
  const double u = (t - c) / (1.0 + t * c);
  const double w = u * u;
  const double r = kAtanOfSixteenths[i] + (u + u * w * atan_series(w));
  const int octant = static_cast<int>(ay > ax) | (static_cast<int>(std::signbit(x)) << 1);
  const double angle = (kOctantBaseHi[octant] + kOctantSign[octant] * r) + kOctantBaseLo[octant];
  return std::copysign(angle, y);
}

#if defined(__GNUC__)
// fast_atan2 in lanes, bit for bit in every lane where fast_atan2 would not
// hand (y, x) to libm; those lanes are cleared in *ok (their result is junk).
template <class D, class I>
SETLOC_HOT_INLINE D atan2_lanes(D y, D x, I* ok) {
  const D ax = abs_lanes<D, I>(x);
  const D ay = abs_lanes<D, I>(y);
  const D sum = ax + ay;
  *ok &= (sum > 0.0) & (sum <= 1.7976931348623157e308);
  const I steep = ay > ax;
  const D num = select(steep, ax, ay);
  const D den = select(steep, ay, ax);
  const D t = num / den;
  const D shifted = t * 16.0 + kRoundShift;
  const D c = (shifted - kRoundShift) * 0.0625;
  const I i = std::bit_cast<I>(shifted) & 31;
  const D u = (t - c) / (1.0 + t * c);
  const D w = u * u;
  D base;
  for (int k = 0; k < static_cast<int>(sizeof(D) / sizeof(double)); ++k) {
    base[k] = kAtanOfSixteenths[i[k]];
  }
  const D r = base + (u + u * w * atan_series(w));
  // The octant tables by masks: entries 1 and 3 (steep) share base_hi and
  // base_lo, entry 2 is x < 0 alone; the sign of r flips for one of the two.
  const I negative_x = std::bit_cast<I>(x) < 0;
  const D zero{};
  const D hi = select(steep, zero + kOctantBaseHi[1],
                      select(negative_x, zero + kOctantBaseHi[2], zero + kOctantBaseHi[0]));
  const D lo = select(steep, zero + kOctantBaseLo[1],
                      select(negative_x, zero + kOctantBaseLo[2], zero + kOctantBaseLo[0]));
  const D sign = select(steep ^ negative_x, zero + kOctantSign[1], zero + kOctantSign[0]);
  return copysign_lanes<D, I>((hi + sign * r) + lo, y);
}
#endif

}  // namespace setloc::planar::detail
