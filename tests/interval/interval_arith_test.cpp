#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cfenv>
#include <limits>

#include "quad_reference.hpp"
#include "setloc/interval.hpp"

namespace setloc {
namespace {

using testing::DoubleSampler;
using testing::encloses;
using testing::quad;

constexpr int kTrials = 1'000'000;

// One million seeded point pairs per operation: [x] op [y] holds x op y.
void check_point_operations(std::uint64_t seed, int trials, std::atomic<int>* failures) {
  DoubleSampler s(seed);
  for (int i = 0; i < trials; ++i) {
    const double x = s.any_finite();
    const double y = s.any_finite();
    const quad qx = x, qy = y;
    const Interval ix(x), iy(y);
    if (!encloses(ix + iy, qx + qy)) ++*failures;
    if (!encloses(ix - iy, qx - qy)) ++*failures;
    if (!encloses(ix * iy, qx * qy)) ++*failures;
    if (y != 0.0 && !encloses(ix / iy, qx / qy)) ++*failures;
    if (!encloses(sqr(ix), qx * qx)) ++*failures;
    if (x >= 0.0 && !encloses(sqrt(ix), sqrtq(qx))) ++*failures;
  }
}

TEST(IntervalArithmetic, EveryOperationEnclosesAMillionRandomPointResults) {
  std::atomic<int> failures{0};
  check_point_operations(20261213, kTrials, &failures);
  EXPECT_EQ(failures.load(), 0);
}

TEST(IntervalArithmetic, RandomIntervalsEncloseEveryPointCombination) {
  DoubleSampler s(42);
  int failures = 0;
  for (int i = 0; i < kTrials / 4; ++i) {
    double a = s.moderate(), b = s.moderate(), c = s.moderate(), d = s.moderate();
    if (a > b) std::swap(a, b);
    if (c > d) std::swap(c, d);
    const Interval x(a, b), y(c, d);
    const Interval sum = x + y, diff = x - y, prod = x * y, quot = x / y, sq = sqr(x);
    for (int k = 0; k < 4; ++k) {
      // corners and interior points: products attain extremes at corners
      const double u = k == 0 ? a : k == 1 ? b : s.uniform(a, b);
      const double v = k == 0 ? d : k == 1 ? c : s.uniform(c, d);
      const quad qu = u, qv = v;
      if (!encloses(sum, qu + qv)) ++failures;
      if (!encloses(diff, qu - qv)) ++failures;
      if (!encloses(prod, qu * qv)) ++failures;
      if (v != 0.0 && !encloses(quot, qu / qv)) ++failures;
      if (!encloses(sq, qu * qu)) ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalArithmetic, DecimalProductsLike41TimesPointOneAreEnclosed) {
  // 0.1 is not a double: Interval::around(0.1) holds the real 1/10.
  const quad tenth = 1.0Q / 10.0Q;
  for (int n = 1; n <= 100000; ++n) {
    const Interval p = Interval::around(0.1) * Interval(static_cast<double>(n));
    ASSERT_TRUE(encloses(p, tenth * n)) << n;
    const Interval q = Interval(static_cast<double>(n)) / Interval(10.0);
    ASSERT_TRUE(encloses(q, tenth * n)) << n;
  }
  const Interval x = Interval(41.0) * Interval::around(0.1);
  EXPECT_LT(x.lo(), 4.1);
  EXPECT_GT(x.hi(), 4.1);
}

TEST(IntervalArithmetic, SignedZerosBehaveAsZero) {
  const Interval pz(0.0), nz(-0.0);
  EXPECT_TRUE((pz * Interval(-3.0, 5.0)).contains(0.0));
  EXPECT_TRUE((nz + pz).contains(0.0));
  EXPECT_TRUE((Interval(-0.0, 0.0) * Interval(1e308)).contains(0.0));
  EXPECT_TRUE(sqrt(Interval(-0.0, 4.0)).contains(0.0));
  EXPECT_TRUE(sqrt(Interval(-0.0, 4.0)).contains(2.0));
  // No real x satisfies x * 0 = 1, but as the limit of 1 / y for y -> 0 the
  // quotient may be anything: the whole line, never an empty "no solution".
  EXPECT_EQ(Interval(1.0) / Interval(-0.0, 0.0), Interval::entire());
}

TEST(IntervalArithmetic, HugeMagnitudesOverflowToInfiniteBoundsNotToEmpty) {
  const Interval big(1e308);
  const Interval sum = big + big;
  EXPECT_FALSE(sum.is_empty());
  EXPECT_LE(sum.lo(), std::numeric_limits<double>::max());
  EXPECT_EQ(sum.hi(), std::numeric_limits<double>::infinity());
  const Interval prod = big * Interval(10.0);
  EXPECT_EQ(prod.hi(), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(prod.is_empty());
  // 0 * inf is undefined for reals but must not become "empty".
  const Interval z = Interval(0.0, 1.0) * Interval(0.0, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(z.is_empty());
  EXPECT_TRUE(z.contains(0.0));
}

TEST(IntervalArithmetic, TinyMagnitudesUnderflowOutwardNotToZero) {
  const double tiny = 0x1p-1000;
  const Interval p = Interval(tiny) * Interval(tiny);  // 2^-2000: below every double
  EXPECT_TRUE(encloses(p, static_cast<quad>(tiny) * tiny));
  EXPECT_LT(p.lo(), 0.0 + 1e-300);
  EXPECT_GT(p.hi(), 0.0);
  const Interval q = Interval(std::numeric_limits<double>::denorm_min()) / Interval(3.0);
  EXPECT_GT(q.hi(), 0.0);
  EXPECT_TRUE(encloses(q, static_cast<quad>(std::numeric_limits<double>::denorm_min()) / 3));
}

TEST(IntervalArithmetic, DivisionByAnIntervalHoldingZeroIsTheWholeLine) {
  const Interval q = Interval(1.0, 2.0) / Interval(-1.0, 1.0);
  EXPECT_TRUE(q.contains(1e300));
  EXPECT_TRUE(q.contains(-1e300));
}

TEST(IntervalArithmetic, SqrtOfTheNegativePartIsEmptyAndClipped) {
  EXPECT_TRUE(sqrt(Interval(-4.0, -1.0)).is_empty());
  const Interval r = sqrt(Interval(-1.0, 2.0));
  EXPECT_EQ(r.lo(), 0.0);
  EXPECT_TRUE(encloses(r, sqrtq(2.0Q)));
}

TEST(IntervalArithmetic, EnclosureHoldsInEveryTbbWorkerThread) {
  std::atomic<int> failures{0};
  tbb::parallel_for(0, 16, [&](int chunk) {
    check_point_operations(1000 + static_cast<std::uint64_t>(chunk), kTrials / 16, &failures);
  });
  EXPECT_EQ(failures.load(), 0);
}

TEST(IntervalArithmetic, EnclosureHoldsWhateverTheThreadRoundingMode) {
  for (int mode : {FE_UPWARD, FE_DOWNWARD, FE_TOWARDZERO}) {
    std::atomic<int> failures{0};
    const int saved = std::fegetround();
    std::fesetround(mode);
    check_point_operations(77 + static_cast<std::uint64_t>(mode), kTrials / 10, &failures);
    std::fesetround(saved);
    EXPECT_EQ(failures.load(), 0) << "rounding mode " << mode;
  }
}

TEST(IntervalArithmetic, SetOperationsFollowTheirDefinitions) {
  const Interval a(1.0, 3.0), b(2.0, 5.0), c(4.0, 6.0);
  EXPECT_EQ(intersect(a, b), Interval(2.0, 3.0));
  EXPECT_TRUE(intersect(a, c).is_empty());
  EXPECT_EQ(hull(a, c), Interval(1.0, 6.0));
  EXPECT_TRUE(Interval(3.0, 1.0).is_empty());
  EXPECT_TRUE(Interval::empty().subset_of(a));
  EXPECT_TRUE(a.intersects(b));
  EXPECT_FALSE(a.intersects(c));
  EXPECT_TRUE((Interval::empty() + a).is_empty());
  EXPECT_EQ(Interval(-2.0, 1.0).mig(), 0.0);
  EXPECT_EQ(Interval(-2.0, -1.0).mig(), 1.0);
  EXPECT_EQ(Interval(-2.0, 1.0).mag(), 2.0);
}

}  // namespace
}  // namespace setloc
