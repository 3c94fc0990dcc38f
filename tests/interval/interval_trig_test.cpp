#include <gtest/gtest.h>

#include <cfenv>
#include <cmath>

#include "quad_reference.hpp"
#include "setloc/interval.hpp"

namespace setloc {
namespace {

using testing::DoubleSampler;
using testing::encloses;
using testing::quad;

constexpr int kTrials = 1'000'000;

TEST(IntervalTrig, SinAndCosEncloseAMillionRandomPoints) {
  DoubleSampler s(7);
  int failures = 0;
  for (int i = 0; i < kTrials; ++i) {
    const double x = i % 2 ? s.uniform(-20.0, 20.0) : s.moderate();
    const quad q = x;
    if (!encloses(sin(Interval(x)), sinq(q))) ++failures;
    if (!encloses(cos(Interval(x)), cosq(q))) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalTrig, SinAndCosOfRandomIntervalsHoldInteriorPointsAndExtrema) {
  DoubleSampler s(8);
  int failures = 0;
  for (int i = 0; i < kTrials / 4; ++i) {
    const double a = s.uniform(-30.0, 30.0);
    const double w = std::ldexp(s.uniform(0.0, 1.0), -static_cast<int>(s.bits() % 40)) * 7.0;
    const Interval x(a, a + w);
    const Interval sx = sin(x), cx = cos(x);
    for (int k = 0; k < 4; ++k) {
      const double u = k == 0 ? x.lo() : k == 1 ? x.hi() : s.uniform(x.lo(), x.hi());
      if (!encloses(sx, sinq(u))) ++failures;
      if (!encloses(cx, cosq(u))) ++failures;
    }
    // Every multiple of pi/2 inside the interval puts its extremum in the result.
    for (long m = static_cast<long>(std::floor(x.lo() / M_PI_2)) - 1;
         m <= static_cast<long>(std::ceil(x.hi() / M_PI_2)) + 1; ++m) {
      const quad p = m * (M_PIq / 2);
      if (p < x.lo() || p > x.hi()) continue;
      if (!encloses(sx, sinq(p))) ++failures;
      if (!encloses(cx, cosq(p))) ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalTrig, ArgumentsNextToMultiplesOfHalfPiAreEnclosed) {
  // The doubles a few ulps either side of k * pi / 2: where cos or sin is
  // near 0 and where extrema are easy to miss.
  int failures = 0;
  for (long k = -200000; k <= 200000; k += (k > -1000 && k < 1000) ? 1 : 997) {
    const double centre = static_cast<double>(k * (M_PIq / 2));
    double lo = centre, hi = centre;
    for (int j = 0; j < 4; ++j) {
      lo = std::nextafter(lo, -INFINITY);
      hi = std::nextafter(hi, INFINITY);
    }
    for (double x = lo; x <= hi; x = std::nextafter(x, INFINITY)) {
      if (!encloses(sin(Interval(x)), sinq(x))) ++failures;
      if (!encloses(cos(Interval(x)), cosq(x))) ++failures;
    }
    // Intervals that just hold, or just miss, the multiple itself.
    const quad p = k * (M_PIq / 2);
    const Interval around(lo, hi);
    if (!encloses(sin(around), sinq(p))) ++failures;
    if (!encloses(cos(around), cosq(p))) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalTrig, WideAndHugeArgumentsGiveTheWholeRange) {
  EXPECT_EQ(sin(Interval(0.0, 7.0)), Interval(-1.0, 1.0));
  EXPECT_EQ(cos(Interval(-1e300, 1e300)), Interval(-1.0, 1.0));
  EXPECT_EQ(cos(Interval(1e20)), Interval(-1.0, 1.0));
  EXPECT_TRUE(sin(Interval::empty()).is_empty());
  const Interval c = cos(Interval(-0.0, 0.0));
  EXPECT_EQ(c.hi(), 1.0);
  EXPECT_TRUE(c.contains(1.0));
}

TEST(IntervalTrig, Atan2EnclosesAMillionRandomBoxesAtCornersAndInside) {
  DoubleSampler s(9);
  int failures = 0;
  for (int i = 0; i < kTrials / 4; ++i) {
    double a = s.uniform(-10.0, 10.0),
           b = a + std::ldexp(s.uniform(0, 1), -static_cast<int>(s.bits() % 30));
    double c = s.uniform(-10.0, 10.0),
           d = c + std::ldexp(s.uniform(0, 1), -static_cast<int>(s.bits() % 30));
    const Interval y(a, b), x(c, d);
    const Interval t = atan2(y, x);
    for (int k = 0; k < 4; ++k) {
      const double yy = k == 0 ? a : k == 1 ? b : s.uniform(a, b);
      const double xx = k == 0 ? d : k == 1 ? c : s.uniform(c, d);
      if (yy == 0.0 && xx == 0.0) continue;
      if (!encloses(t, atan2q(yy, xx))) ++failures;
    }
  }
  for (int i = 0; i < kTrials; ++i) {
    const double yy = s.moderate(), xx = s.moderate();
    if (!encloses(atan2(Interval(yy), Interval(xx)), atan2q(yy, xx))) ++failures;
  }
  EXPECT_EQ(failures, 0);
}

TEST(IntervalTrig, Atan2OnTheCutAndAroundTheOriginIsConservative) {
  const double pi_hi = pi().hi();
  // y in [0, 1], x < 0: from atan2(1, -1) up to pi (the cut belongs to +pi).
  const Interval t = atan2(Interval(0.0, 1.0), Interval(-2.0, -1.0));
  EXPECT_TRUE(encloses(t, M_PIq));
  EXPECT_TRUE(encloses(t, atan2q(1.0Q, -1.0Q)));
  // Meeting the cut from both sides, or holding the origin: the whole circle.
  EXPECT_EQ(atan2(Interval(-1.0, 1.0), Interval(-2.0, -1.0)), Interval(-pi_hi, pi_hi));
  EXPECT_EQ(atan2(Interval(-1.0, 1.0), Interval(-1.0, 1.0)), Interval(-pi_hi, pi_hi));
  // Right half plane straddling y = 0 is an ordinary arc.
  const Interval r = atan2(Interval(-1.0, 1.0), Interval(1.0, 2.0));
  EXPECT_TRUE(encloses(r, -M_PIq / 4));
  EXPECT_TRUE(encloses(r, M_PIq / 4));
  EXPECT_LT(r.width(), 1.6);
}

TEST(IntervalTrig, AtanAsinAcosEncloseRandomPoints) {
  DoubleSampler s(10);
  int failures = 0;
  for (int i = 0; i < kTrials; ++i) {
    const double x = s.moderate();
    if (!encloses(atan(Interval(x)), atanq(x))) ++failures;
    const double u = s.uniform(-1.0, 1.0);
    if (!encloses(asin(Interval(u)), asinq(u))) ++failures;
    if (!encloses(acos(Interval(u)), acosq(u))) ++failures;
  }
  EXPECT_EQ(failures, 0);
  EXPECT_TRUE(encloses(asin(Interval(-2.0, 1.0)), -M_PIq / 2));
  EXPECT_TRUE(encloses(acos(Interval(-1.0)), M_PIq));
  EXPECT_TRUE(asin(Interval(1.5, 2.0)).is_empty());
}

TEST(IntervalTrig, LibmStaysWithinTheAssumedErrorBound) {
  // Assumption A1: libm in round-to-nearest is within 2 ulp; the widening is
  // kLibmWidenUlps. Measure the worst error on random arguments and demand
  // the documented margin.
  DoubleSampler s(11);
  double worst = 0.0;
  auto ulps = [](double got, quad exact) {
    const double e = static_cast<double>(exact);
    const double ulp = std::nextafter(std::fabs(e), INFINITY) - std::fabs(e);
    return static_cast<double>(fabsq(static_cast<quad>(got) - exact)) / ulp;
  };
  for (int i = 0; i < kTrials / 4; ++i) {
    const double x = s.uniform(-100.0, 100.0);
    worst = std::fmax(worst, ulps(std::sin(x), sinq(x)));
    worst = std::fmax(worst, ulps(std::cos(x), cosq(x)));
    worst = std::fmax(worst, ulps(std::atan(x), atanq(x)));
    const double y = s.uniform(-100.0, 100.0);
    worst = std::fmax(worst, ulps(std::atan2(y, x), atan2q(y, x)));
  }
  RecordProperty("worst_libm_error_ulps", std::to_string(worst));
  EXPECT_LE(worst, 2.0);
  EXPECT_GE(kLibmWidenUlps, 2);
}

TEST(IntervalTrig, TrigIgnoresACallerThatLeftADirectedRoundingMode) {
  DoubleSampler s(12);
  int failures = 0;
  const int saved = std::fegetround();
  std::fesetround(FE_UPWARD);
  for (int i = 0; i < kTrials / 10; ++i) {
    const double x = s.uniform(-10.0, 10.0);
    if (!encloses(sin(Interval(x)), sinq(x))) ++failures;
    if (!encloses(cos(Interval(x)), cosq(x))) ++failures;
  }
  const int after = std::fegetround();
  std::fesetround(saved);
  EXPECT_EQ(after, FE_UPWARD) << "the caller's mode must be restored";
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace setloc
