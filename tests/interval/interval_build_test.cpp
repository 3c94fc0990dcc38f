// Tests that fail when the build loses the guarantee: fast-math flags, flush
// to zero, contraction into FMA, or a rounding policy that stopped widening.
#include <gtest/gtest.h>

#include <cfenv>
#include <cfloat>
#include <cmath>

#include "setloc/interval.hpp"

double setloc_probe_multiply_add(double a, double b, double c);

namespace setloc {
namespace {

TEST(IntervalBuild, SelfCheckPassesOnTheTestThread) {
  const char* why = nullptr;
  EXPECT_TRUE(interval_self_check(&why)) << why;
}

// The check holds in whatever rounding mode a caller leaves: it measures enclosures, not the
// nearest mode's results (in the upward mode 1 + 2^-60 rounds to 1's successor, and the lower
// bound is then 1 exactly, still an enclosure).
TEST(IntervalBuild, SelfCheckPassesInEveryRoundingMode) {
  const int saved = std::fegetround();
  for (const int mode : {FE_TONEAREST, FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
    ASSERT_EQ(std::fesetround(mode), 0);
    const char* why = nullptr;
    const bool ok = interval_self_check(&why);
    std::fesetround(saved);
    EXPECT_TRUE(ok) << "mode " << mode << ": " << why;
  }
}

TEST(IntervalBuild, DoublesAreEvaluatedWithoutExcessPrecision) { EXPECT_EQ(FLT_EVAL_METHOD, 0); }

TEST(IntervalBuild, MultiplyAddIsNotContractedIntoFma) {
  // a * b is inexact; an FMA would keep its low bits and change the sum.
  const double a = 1.0 + 0x1p-30, b = 1.0 - 0x1p-30, c = -1.0;
  const double product = a * b;  // exact 1 - 2^-60 rounds to 1.0
  EXPECT_EQ(setloc_probe_multiply_add(a, b, c), product + c);
  EXPECT_NE(std::fma(a, b, c), product + c);  // the probe can tell them apart
}

TEST(IntervalBuild, EveryResultIsWidenedEvenWhenExact) {
  const Interval x = Interval(2.0) * Interval(3.0);
  EXPECT_LT(x.lo(), 6.0);
  EXPECT_GT(x.hi(), 6.0);
  const Interval y = Interval(1.0) + Interval(0x1p-60);
  EXPECT_LT(y.lo(), 1.0);
  EXPECT_GT(y.hi(), 1.0);
}

TEST(IntervalBuild, SubnormalsAreNotFlushedToZero) {
  volatile double tiny = 0x1p-1070;
  EXPECT_GT(tiny * 0.5, 0.0);
}

}  // namespace
}  // namespace setloc
