// Numbers read from text are enclosed as the decimals they were written as
// (assumption A5, docs/guarantee.md), and no operation on non-empty operands
// gives an empty interval that a caller could read as "no solution".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "quad_reference.hpp"
#include "setloc/interval.hpp"

namespace setloc {
namespace {

using testing::quad;

// Whether lo <= M * 10^-e <= hi, exactly: lo * 5^e needs 53 + 47 bits (e <= 20)
// and 2^e scales exactly, so the comparison in 113-bit arithmetic is exact.
bool holds_decimal(const Interval& x, std::uint64_t mantissa, int e, bool negative) {
  quad p5 = 1;
  for (int k = 0; k < e; ++k) p5 *= 5;
  const quad m = static_cast<quad>(mantissa) * (negative ? -1 : 1);
  const quad lo = ldexpq(static_cast<quad>(x.lo()) * p5, e);
  const quad hi = ldexpq(static_cast<quad>(x.hi()) * p5, e);
  return lo <= m && m <= hi;
}

TEST(DecimalInputs, EveryParsedDecimalLiesInItsEnclosure) {
  std::mt19937_64 rng(20261217);
  int failures = 0, inexact = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const int digits = 1 + static_cast<int>(rng() % 17);
    std::uint64_t m = 0;
    for (int d = 0; d < digits; ++d) m = 10 * m + rng() % 10;
    const int e = static_cast<int>(rng() % 21);
    const bool negative = rng() & 1;
    // "M e-E" as a scene would write it, parsed as the JSON reader does (strtod).
    const std::string text = (negative ? "-" : "") + std::to_string(m) + "e-" + std::to_string(e);
    const double v = std::strtod(text.c_str(), nullptr);
    if (!holds_decimal(Interval(v), m, e, negative)) ++inexact;
    if (!holds_decimal(decimal(v), m, e, negative)) ++failures;
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(inexact, 100000) << "most decimals are not doubles: the widening matters";
}

TEST(DecimalInputs, PointThreeIsEnclosedAlthoughItsNearestDoubleIsBelowIt) {
  const double v = 0.3;
  EXPECT_FALSE(holds_decimal(Interval(v), 3, 1, false));
  EXPECT_TRUE(holds_decimal(decimal(v), 3, 1, false));
}

TEST(DecimalInputs, ABoundIsSymmetricAndHoldsItsDecimal) {
  const Interval b = decimal_bound(0.1);
  EXPECT_EQ(b.lo(), -b.hi());
  EXPECT_TRUE(holds_decimal(b, 1, 1, false));
  EXPECT_TRUE(holds_decimal(b, 1, 1, true));
  // A bound of 0 is a bound of 0 (and the smallest step either side).
  const Interval z = decimal_bound(0.0);
  EXPECT_TRUE(z.contains(0.0));
  EXPECT_LE(z.hi(), std::numeric_limits<double>::denorm_min());
}

TEST(DecimalInputs, ReducedAnglesOfHugeDecimalsKeepTheDecimalsUncertainty) {
  // 1e6 + 0.1 degrees: its double is 1.16e-10 from the neighbours, which is
  // far more than an ulp of the reduced angle 280.1.
  const double v = 1000000.1;
  const Interval r = decimal_mod(v, 360.0);
  EXPECT_TRUE(r.contains(std::fmod(v, 360.0)));
  const double ulp = std::nextafter(v, INFINITY) - v;
  EXPECT_LE(r.lo(), std::fmod(v, 360.0) - ulp);
  EXPECT_GE(r.hi(), std::fmod(v, 360.0) + ulp);
  // The exact decimal 1000000.1 reduces to 280.1: exactly, 10 * lo <= 2801 <= 10 * hi.
  EXPECT_TRUE(holds_decimal(r, 2801, 1, false));
  EXPECT_EQ(decimal_mod(INFINITY, 360.0), Interval::entire());
  // Small angles: the reduction is exact and the enclosure an ulp wide.
  EXPECT_TRUE(holds_decimal(decimal_mod(-725.5, 360.0), 55, 1, true));
}

TEST(IntervalDivision, DividingByThePointZeroGivesTheWholeLineNotEmpty) {
  for (const Interval& x :
       {Interval(1.0, 2.0), Interval(-3.0, -1.0), Interval(0.0), Interval(-1.0, 1.0)}) {
    const Interval q = x / Interval(0.0);
    EXPECT_FALSE(q.is_empty()) << x;
    EXPECT_EQ(q, Interval::entire()) << x;
    EXPECT_EQ(x / Interval(-0.0), Interval::entire()) << x;
  }
  EXPECT_TRUE((Interval::empty() / Interval(0.0)).is_empty());
  // A divisor touching zero gives the half-line of the limit.
  const Interval h = Interval(5.0, 15.0) / Interval(0.0, 2.0);
  EXPECT_EQ(h.hi(), INFINITY);
  EXPECT_LE(h.lo(), 2.5);
  EXPECT_EQ((Interval(0.0) / Interval(0.0, 2.0)).lo(), 0.0);
}

TEST(IntervalDivision, NoOperationOnNonEmptyOperandsIsEmptyExceptWhereProven) {
  // Every binary operation of the core on edge operands: 0, -0, point
  // intervals, intervals touching 0, infinite bounds. Only sqrt of a wholly
  // negative interval may be empty (no real root: a proof).
  const double inf = INFINITY;
  const Interval edges[] = {Interval(0.0),           Interval(-0.0),      Interval(0.0, 1.0),
                            Interval(-1.0, 0.0),     Interval(-1.0, 1.0), Interval(2.0),
                            Interval(0.0, inf),      Interval(-inf, 0.0), Interval::entire(),
                            Interval(1e-300, 1e300), Interval(inf, inf)};
  for (const Interval& x : edges) {
    for (const Interval& y : edges) {
      EXPECT_FALSE((x + y).is_empty() && !(x.lo() == inf && y.lo() == -inf)) << x << " + " << y;
      EXPECT_FALSE((x * y).is_empty()) << x << " * " << y;
      EXPECT_FALSE((x / y).is_empty()) << x << " / " << y;
      EXPECT_FALSE((x - y).is_empty()) << x << " - " << y;
    }
    EXPECT_FALSE(sqr(x).is_empty()) << x;
    EXPECT_EQ(sqrt(x).is_empty(), x.hi() < 0.0) << x;
  }
}

}  // namespace
}  // namespace setloc
