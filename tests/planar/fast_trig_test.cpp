// The solvers' private sin/cos, cot and atan2 kernels against libm, in ulp of the
// libm result, over seeded arguments of every magnitude and the special values.
#include "planar/fast_trig.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace setloc::planar::detail {
namespace {

constexpr double kPi = 3.141592653589793;

double ulps(double value, double reference) {
  if (value == reference) return 0.0;
  const double ulp = std::nextafter(std::fabs(reference), INFINITY) - std::fabs(reference);
  return std::fabs(value - reference) / ulp;
}

// Arguments in turn uniform in [-span, span], near multiples of pi/2 (where
// the reduction cancels), and tiny.
class TrialArguments {
 public:
  TrialArguments(std::uint64_t seed, double span)
      : rng_(seed),
        wide_(-span, span),
        quarter_(-static_cast<int>(span / (kPi / 2)), static_cast<int>(span / (kPi / 2))) {}
  double operator()(int n) {
    return n % 3 == 0   ? wide_(rng_)
           : n % 3 == 1 ? quarter_(rng_) * (kPi / 2) + tiny_(rng_)
                        : tiny_(rng_);
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> wide_;
  std::uniform_int_distribution<int> quarter_;
  std::uniform_real_distribution<double> tiny_{-1e-6, 1e-6};
};

TEST(FastSincos, IsWithinTwoUlpOfLibm) {
  TrialArguments argument(1, 628.0);
  double worst = 0.0;
  for (int n = 0; n < 2000000; ++n) {
    const double a = argument(n);
    const SinCos sc = fast_sincos(a);
    worst = std::fmax(worst, std::fmax(ulps(sc.s, std::sin(a)), ulps(sc.c, std::cos(a))));
  }
  EXPECT_LE(worst, 2.0);
}

TEST(FastSincos, HandlesZerosLargeArgumentsAndNonFiniteOnes) {
  EXPECT_EQ(fast_sincos(0.0).s, 0.0);
  EXPECT_EQ(fast_sincos(0.0).c, 1.0);
  EXPECT_TRUE(std::signbit(fast_sincos(-0.0).s));
  for (const double a : {1e5, -1e5, 1e6, 3e12, -7e300}) {
    EXPECT_LE(ulps(fast_sincos(a).s, std::sin(a)), 2.0) << a;
    EXPECT_LE(ulps(fast_sincos(a).c, std::cos(a)), 2.0) << a;
  }
  EXPECT_TRUE(std::isnan(fast_sincos(std::numeric_limits<double>::quiet_NaN()).s));
  EXPECT_TRUE(std::isnan(fast_sincos(std::numeric_limits<double>::infinity()).c));
}

// cot against libm's cos / sin (each within 1 ulp, their ratio taken in long
// double): the Pade kernel adds at most 3 ulp, the reference up to 2.
TEST(FastCot, IsWithinFiveUlpOfLibmsCosOverSin) {
  TrialArguments argument(4, 20.0);
  double worst = 0.0;
  for (int n = 0; n < 1000000; ++n) {
    const double a = argument(n);
    if (a == 0.0) continue;
    const double reference = static_cast<double>(static_cast<long double>(std::cos(a)) /
                                                 static_cast<long double>(std::sin(a)));
    worst = std::fmax(worst, ulps(fast_cot(a, 1e300), reference));
  }
  EXPECT_LE(worst, 5.0);
}

TEST(FastCot, SaturatesAtZeroAndHandlesLargeAndNonFiniteArguments) {
  EXPECT_EQ(fast_cot(0.0, 1e16), 1e16);
  EXPECT_EQ(fast_cot(-0.0, 1e16), -1e16);
  EXPECT_EQ(fast_cot(1e-20, 1e16), 1e16);
  EXPECT_NEAR(fast_cot(kPi / 4, 1e16), 1.0, 1e-15);
  EXPECT_NEAR(fast_cot(kPi / 2, 1e16), 0.0, 1e-15);
  for (const double a : {1e5 + 0.5, -3e7, 7e12}) {
    const double reference = std::cos(a) / std::sin(a);
    EXPECT_NEAR(fast_cot(a, 1e16), reference, 1e-12 * std::fabs(reference)) << a;
  }
  EXPECT_TRUE(std::isnan(fast_cot(std::numeric_limits<double>::quiet_NaN(), 1e16)));
  EXPECT_TRUE(std::isnan(fast_cot(std::numeric_limits<double>::infinity(), 1e16)));
}

TEST(FastCot3, GivesTheBitsOfThreeScalarCalls) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> wide(-30.0, 30.0);
  const double specials[] = {0.0, -0.0, 1e5, -1e5, 2e5, kPi / 4, -kPi / 2, 1e-300};
  for (int n = 0; n < 200000; ++n) {
    const double a0 = n < 64 ? specials[n % 8] : wide(rng);
    const double a1 = n < 64 ? specials[(n / 8) % 8] : wide(rng);
    const double a2 = wide(rng);
    double t0, t1, t2;
    fast_cot3(a0, a1, a2, 1e16, &t0, &t1, &t2);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(t0), std::bit_cast<std::uint64_t>(fast_cot(a0, 1e16)))
        << a0;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(t1), std::bit_cast<std::uint64_t>(fast_cot(a1, 1e16)))
        << a1;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(t2), std::bit_cast<std::uint64_t>(fast_cot(a2, 1e16)))
        << a2;
  }
}

TEST(FastSincos2, GivesTheBitsOfTwoScalarCalls) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> wide(-300.0, 300.0);
  const double specials[] = {0.0, -0.0, 1e5, -1e5, 2e5, kPi / 4, -kPi / 2, 1e-300};
  for (int n = 0; n < 200000; ++n) {
    const double a0 = n < 64 ? specials[n % 8] : wide(rng);
    const double a1 = n < 64 ? specials[n / 8] : wide(rng);
    SinCos p0, p1;
    fast_sincos2(a0, a1, &p0, &p1);
    const SinCos q0 = fast_sincos(a0), q1 = fast_sincos(a1);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(p0.s), std::bit_cast<std::uint64_t>(q0.s)) << a0;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(p0.c), std::bit_cast<std::uint64_t>(q0.c)) << a0;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(p1.s), std::bit_cast<std::uint64_t>(q1.s)) << a1;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(p1.c), std::bit_cast<std::uint64_t>(q1.c)) << a1;
  }
}

TEST(FastAtan2, IsWithinTwoUlpOfLibm) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> decades(-300.0, 300.0);
  double worst = 0.0;
  for (int n = 0; n < 2000000; ++n) {
    double y = unit(rng), x = unit(rng);
    if (n % 2 == 1) {  // any magnitudes and ratios
      y *= std::pow(10.0, decades(rng));
      x *= std::pow(10.0, decades(rng));
    }
    worst = std::fmax(worst, ulps(fast_atan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst, 2.0);
}

TEST(FastAtan2, KeepsLibmsConventionsAtZerosAndInfinities) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double y : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
    for (const double x : {0.0, -0.0, 1.0, -1.0, inf, -inf}) {
      const double r = fast_atan2(y, x);
      EXPECT_EQ(r, std::atan2(y, x)) << y << " " << x;
      EXPECT_EQ(std::signbit(r), std::signbit(std::atan2(y, x))) << y << " " << x;
    }
  }
  EXPECT_TRUE(std::isnan(fast_atan2(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  EXPECT_TRUE(std::isnan(fast_atan2(1.0, std::numeric_limits<double>::quiet_NaN())));
}

}  // namespace
}  // namespace setloc::planar::detail
