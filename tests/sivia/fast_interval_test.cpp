#include "sivia/fast_interval.hpp"

#include <gtest/gtest.h>
#include <quadmath.h>

#include <bit>
#include <cfenv>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>

#include "sivia_testing.hpp"

// Compiled with -frounding-math: the operations below run in the mode fesetround sets.
namespace setloc::sivia {
namespace {

constexpr int kModes[] = {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO};

class RoundingMode {
 public:
  explicit RoundingMode(int mode) : saved_(std::fegetround()) { std::fesetround(mode); }
  ~RoundingMode() { std::fesetround(saved_); }

 private:
  int saved_;
};

// Doubles over the whole exponent range, subnormals, zeros and powers of two included.
double random_double(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 9);
  std::uniform_int_distribution<int> exponent(-1074, 1000);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  const double sign = rng() & 1 ? -1.0 : 1.0;
  switch (kind(rng)) {
    case 0:
      return sign * std::ldexp(1.0, exponent(rng));  // a power of two
    case 1:
      return sign * std::numeric_limits<double>::denorm_min() * static_cast<double>(rng() % 5000);
    case 2:
      return 0.0;
    default:
      return sign * std::ldexp(mantissa(rng), std::uniform_int_distribution<int>(-1060, 998)(rng));
  }
}

using Step = double (*)(double);

// up(x) >= succ(x) and down(x) <= pred(x), at most three steps out, for every x drawn (and the
// edge cases first), in every rounding mode.
void expect_steps_pass_neighbours(Step up_step, Step down_step, bool nonneg) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const double edges[] = {0.0,
                          -0.0,
                          std::numeric_limits<double>::denorm_min(),
                          0x1p-1022,
                          0x1p-1022 - 0x1p-1074,
                          0x1p-1022 + 0x1p-1074,
                          1.0,
                          std::nextafter(1.0, 2.0),
                          std::nextafter(1.0, 0.0),
                          kFastBound,
                          std::nextafter(kFastBound, 0.0)};
  const int n_edges = static_cast<int>(std::size(edges));
  for (int mode : kModes) {
    const RoundingMode rm(mode);
    volatile double one = 1.0, tiny = 0x1p-60;
    ASSERT_EQ(one + tiny > 1.0, mode == FE_UPWARD) << "the rounding mode is not in effect";
    for (int i = 0; i < 200000 + 2 * n_edges; ++i) {
      // The edge cases with both signs (for the non-negative steps as listed, -0 included).
      double x =
          i < 2 * n_edges ? (i % 2 == 0 || nonneg ? 1.0 : -1.0) * edges[i / 2] : random_double(rng);
      if (nonneg && i >= 2 * n_edges) x = std::fabs(x);
      volatile double vx = x;
      const double u = up_step(vx);
      const double d = down_step(vx);
      ASSERT_GE(u, std::nextafter(x, INFINITY)) << x << " mode " << mode;
      ASSERT_LE(d, std::nextafter(x, -INFINITY)) << x << " mode " << mode;
      ASSERT_LE(u, std::nextafter(std::nextafter(std::nextafter(x, INFINITY), INFINITY), INFINITY))
          << x << " mode " << mode;
      ASSERT_GE(d,
                std::nextafter(std::nextafter(std::nextafter(x, -INFINITY), -INFINITY), -INFINITY))
          << x << " mode " << mode;
    }
  }
}

// The steps applied to a computed sum, product, square root and quotient enclose the exact
// result, which __float128 holds exactly (sums and products of these doubles) or checks by
// squaring (roots) or multiplying back (quotients).
void expect_steps_enclose_exact_results(Step up_step, Step down_step, bool nonneg) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  std::uniform_real_distribution<double> mantissa(nonneg ? 0.0 : -2.0, 2.0);
  std::uniform_int_distribution<int> exponent(-40, 40);
  for (int mode : kModes) {
    const RoundingMode rm(mode);
    for (int i = 0; i < 200000; ++i) {
      const double a = std::ldexp(mantissa(rng), exponent(rng));
      const double b = std::ldexp(mantissa(rng), exponent(rng));
      volatile double va = a, vb = b;
      const double sum = va + vb;
      const double product = va * vb;
      const double root = std::sqrt(std::fabs(va));
      const __float128 exact_sum = static_cast<__float128>(a) + static_cast<__float128>(b);
      const __float128 exact_product = static_cast<__float128>(a) * static_cast<__float128>(b);
      ASSERT_LE(static_cast<__float128>(down_step(sum)), exact_sum);
      ASSERT_GE(static_cast<__float128>(up_step(sum)), exact_sum);
      ASSERT_LE(static_cast<__float128>(down_step(product)), exact_product);
      ASSERT_GE(static_cast<__float128>(up_step(product)), exact_product);
      const __float128 lo = static_cast<__float128>(down_step(root));
      const __float128 hi = static_cast<__float128>(up_step(root));
      const __float128 fa = static_cast<__float128>(std::fabs(a));
      ASSERT_LE(lo * lo, fa);
      ASSERT_GE(hi * hi, fa);
      // Quotients (IEEE division is correctly rounded as well): q_lo * b <= a <= q_hi * b for
      // b > 0, in __float128, where the products of two doubles are exact.
      if (b != 0.0) {
        const double quotient = va / vb;
        const double ql = down_step(quotient), qh = up_step(quotient);
        const __float128 fb = static_cast<__float128>(b), fa_signed = static_cast<__float128>(a);
        const __float128 lo_b = static_cast<__float128>(ql) * fb;
        const __float128 hi_b = static_cast<__float128>(qh) * fb;
        ASSERT_LE(b > 0.0 ? lo_b : hi_b, fa_signed) << a << " / " << b << " mode " << mode;
        ASSERT_GE(b > 0.0 ? hi_b : lo_b, fa_signed) << a << " / " << b << " mode " << mode;
      }
    }
  }
}

TEST(FastInterval, UpAndDownStepPastTheNeighboursInEveryRoundingMode) {
  expect_steps_pass_neighbours(up, down, false);
}

TEST(FastInterval, NonNegativeStepsPassTheNeighboursInEveryRoundingMode) {
  expect_steps_pass_neighbours(up_nonneg, down_nonneg, true);
}

TEST(FastInterval, WidenedResultsEncloseExactSumsAndProductsInEveryRoundingMode) {
  expect_steps_enclose_exact_results(up, down, false);
}

TEST(FastInterval, NonNegativeStepsEncloseExactSumsProductsAndRootsInEveryRoundingMode) {
  expect_steps_enclose_exact_results(up_nonneg, down_nonneg, true);
}

TEST(FastInterval, NonNegativeProductsMatchTheCoreAndFallBackOtherwise) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  std::uniform_real_distribution<double> v(-3.0, 3.0);
  for (int i = 0; i < 20000; ++i) {
    const double a = v(rng), b = v(rng), c = v(rng), d = v(rng);
    const Interval x(std::min(a, b), std::max(a, b));
    const Interval y(std::min(c, d), std::max(c, d));
    EXPECT_TRUE((x * y).subset_of(mul_fast(x, y)));
    EXPECT_TRUE(sqr(x).subset_of(sqr_fast(x)));
  }
  EXPECT_TRUE(mul_fast(Interval::empty(), Interval(1.0, 2.0)).is_empty());
  EXPECT_TRUE(within(10.0, Interval(-10.0, 10.0)));
  EXPECT_FALSE(within(10.0, Interval::empty()));
  EXPECT_FALSE(within(10.0, Interval(0.0, INFINITY)));
}

// sqr_bounds holds the exact range of x² (__float128 holds every square of a double exactly),
// finite, on intervals of either sign and straddling 0 with ends up to kFastSqrBound, at that bound
// by name (where the square is 2^1000 = kFastBound), in every rounding mode.
TEST(FastInterval, SqrBoundsEncloseTheSquaresUpToTheirBoundInEveryRoundingMode) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  std::uniform_int_distribution<int> exponent(-1074, 499);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  const auto draw = [&] {
    const double m = std::ldexp(mantissa(rng), exponent(rng));
    return rng() & 1 ? -m : m;
  };
  const double b = kFastSqrBound;
  const double named[][2] = {{b, b},
                             {-b, -b},
                             {-b, b},
                             {0.0, b},
                             {-b, 0.0},
                             {0.0, 0.0},
                             {-0.0, 0.0},
                             {std::nextafter(b, 0.0), b},
                             {std::numeric_limits<double>::denorm_min(), 1.0}};
  for (const int mode : kModes) {
    const RoundingMode in(mode);
    for (int n = 0; n < 20000 + static_cast<int>(std::size(named)); ++n) {
      double lo, hi;
      if (n < static_cast<int>(std::size(named))) {
        lo = named[n][0];
        hi = named[n][1];
      } else {
        lo = draw();
        hi = draw();
        if (hi < lo) std::swap(lo, hi);
      }
      double sq_lo, sq_hi;
      sqr_bounds(lo, hi, &sq_lo, &sq_hi);
      const __float128 l = lo, h = hi;
      const __float128 top = l * l > h * h ? l * l : h * h;
      const __float128 bottom = lo <= 0.0 && hi >= 0.0 ? 0 : (l * l < h * h ? l * l : h * h);
      ASSERT_TRUE(std::isfinite(sq_lo) && std::isfinite(sq_hi)) << lo << " " << hi;
      ASSERT_LE(static_cast<__float128>(sq_lo), bottom) << lo << " " << hi << " mode " << mode;
      ASSERT_GE(static_cast<__float128>(sq_hi), top) << lo << " " << hi << " mode " << mode;
    }
  }
}

// sqrt_rn is std::sqrt bit for bit in every rounding mode (both are the IEEE square root), on
// doubles over the whole range and at the edges by name: zeros of both signs, the smallest
// subnormal, the largest double, infinity; negative arguments and NaN give NaN.
TEST(FastInterval, SqrtRnIsTheCorrectlyRoundedRootInEveryRoundingMode) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const double edges[] = {0.0,
                          -0.0,
                          std::numeric_limits<double>::denorm_min(),
                          std::numeric_limits<double>::min(),
                          1.0,
                          2.0,
                          0x1p-1022 * 3.0,
                          std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::infinity()};
  for (int mode : kModes) {
    const RoundingMode rm(mode);
    for (const double x : edges) {
      volatile double vx = x;
      const double expected = std::sqrt(vx);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(sqrt_rn(vx)), std::bit_cast<std::uint64_t>(expected))
          << x << " mode " << mode;
    }
    for (const double x : {-1.0, -0.5e-300, -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()})
      EXPECT_TRUE(std::isnan(sqrt_rn(x))) << x;
    for (int i = 0; i < 200000; ++i) {
      volatile double vx = std::fabs(random_double(rng));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(sqrt_rn(vx)),
                std::bit_cast<std::uint64_t>(std::sqrt(vx)))
          << vx << " mode " << mode;
    }
  }
}

}  // namespace
}  // namespace setloc::sivia
