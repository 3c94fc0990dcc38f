#include "setloc/measurement.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace setloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d direction(double az_deg, double el_deg) {
  const double a = az_deg * kDeg, e = el_deg * kDeg;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

TEST(Measurement, PairCosinesHoldEveryDirectionWithinTheBounds) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> az(-180.0, 180.0), el(-89.0, 89.0), u(-1.0, 1.0);
  int failures = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Direction m1{az(rng), el(rng)}, m2{az(rng), el(rng)};
    const double ea = 100.0 * (1 + (trial % 3)), ee = 50.0 * (1 + (trial % 2));
    const DirectionBox b1 = direction_box(m1, ea, ee), b2 = direction_box(m2, ea, ee);
    const Interval a = two_cos_between(b1, b2);
    for (int s = 0; s < 20; ++s) {
      // true directions anywhere within the bounds, the bounds themselves included
      const double f = s < 4 ? ((s & 1) ? 1.0 : -1.0) : u(rng);
      const double g = s < 4 ? ((s & 2) ? 1.0 : -1.0) : u(rng);
      const auto d1 =
          direction(m1.azimuth_deg + f * ea / 3600.0, m1.elevation_deg + g * ee / 3600.0);
      const auto d2 =
          direction(m2.azimuth_deg - g * ea / 3600.0, m2.elevation_deg + f * ee / 3600.0);
      const double v = 2.0 * d1.dot(d2);
      if (v < a.lo() - 1e-14 || v > a.hi() + 1e-14) ++failures;
    }
    const auto uv = unit_vector(b1);
    const auto d1 = direction(m1.azimuth_deg, m1.elevation_deg);
    for (int c = 0; c < 3; ++c) {
      if (!uv[c].contains(d1[c]) && std::fabs(d1[c] - uv[c].mid()) > 1e-15) ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
}

TEST(Measurement, PairCosinesAreNotMuchWiderThanTheErrorBoundsImply) {
  // Two directions 60 degrees apart, +-100 arcsec: 2 cos t varies by about
  // 2 sin(60 deg) * 2 * 200 arcsec; the enclosure must stay within 2x of that.
  const Direction m1{10.0, 5.0}, m2{70.0, 5.0};
  const Interval a = two_cos_between(direction_box(m1, 100, 100), direction_box(m2, 100, 100));
  const double expected = 2.0 * std::sin(60.0 * kDeg) * 2.0 * (200.0 / 3600.0) * kDeg;
  EXPECT_GT(a.width(), 0.5 * expected);
  EXPECT_LT(a.width(), 2.0 * expected);
}

TEST(Measurement, AssociationsPickThePairCosinesOfTheirBeaconPairs) {
  StopIntervals s;
  for (int m = 0; m < 3; ++m)
    for (int n = 0; n < 3; ++n) s.a(m, n) = Interval(10.0 * std::min(m, n) + std::max(m, n));
  // association (1, 2, 0): beacon 0 <-> m1, beacon 1 <-> m2, beacon 2 <-> m0
  const auto a = s.for_association({1, 2, 0});
  EXPECT_EQ(a[0], Interval(12.0));  // pair (0,1) -> measurements (1,2)
  EXPECT_EQ(a[1], Interval(2.0));   // pair (1,2) -> measurements (2,0)
  EXPECT_EQ(a[2], Interval(1.0));   // pair (2,0) -> measurements (0,1)
}

}  // namespace
}  // namespace setloc
