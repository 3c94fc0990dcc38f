// The singular set of simulate2d: points on the circle through the beacons (the line of
// collinear ones) are at distance 0, points off it at their known distance, whatever
// the labelling of the beacons.
#include "setloc/sim/singular_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "setloc/sim/simulate2d.hpp"

namespace setloc::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Beacons at three angles on the circle of centre (3, -2) and radius 5.
constexpr planar::Point2 kCentre{3.0, -2.0};
constexpr double kRadius = 5.0;

planar::Point2 on_circle(double t, double r = kRadius) {
  return {kCentre.x + r * std::cos(t), kCentre.y + r * std::sin(t)};
}

const planar::Beacons kOnCircle = {on_circle(0.3), on_circle(2.0), on_circle(4.1)};

// The line y = 20 + 0.75 (x - 10) of the study's collinear configurations; unit normal
// (-0.6, 0.8).
const planar::Beacons kOnLine = {{{10, 20}, {50, 50}, {90, 80}}};

TEST(SingularSet, TheCircleThroughThreeBeaconsIsTheKnownOne) {
  const SingularSet s(kOnCircle);
  ASSERT_FALSE(s.is_line());
  EXPECT_NEAR(s.centre().x, kCentre.x, 1e-13);
  EXPECT_NEAR(s.centre().y, kCentre.y, 1e-13);
  EXPECT_NEAR(s.radius(), kRadius, 1e-13);
}

TEST(SingularSet, PointsOnTheCircleAreMembersAndPointsOffItAreAtTheirRadialDistance) {
  const SingularSet s(kOnCircle);
  for (const planar::Point2& b : kOnCircle) EXPECT_NEAR(s.distance(b.x, b.y), 0.0, 1e-13);
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> angle(-kPi, kPi), offset(-4.9, 20.0);
  for (int t = 0; t < 1000; ++t) {
    const double a = angle(rng), d = offset(rng);
    const planar::Point2 on = on_circle(a);
    EXPECT_NEAR(s.distance(on.x, on.y), 0.0, 1e-13) << a;
    const planar::Point2 off = on_circle(a, kRadius + d);
    EXPECT_NEAR(s.distance(off.x, off.y), std::fabs(d), 1e-13) << a << " " << d;
  }
  EXPECT_NEAR(s.distance(kCentre.x, kCentre.y), kRadius, 1e-13);
}

TEST(SingularSet, CollinearBeaconsGiveTheirLine) {
  const SingularSet s(kOnLine);
  ASSERT_TRUE(s.is_line());
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> along(-100.0, 200.0), offset(-30.0, 30.0);
  for (int t = 0; t < 1000; ++t) {
    const double x = along(rng), d = offset(rng);
    const double y = 20.0 + 0.75 * (x - 10.0);
    EXPECT_NEAR(s.distance(x, y), 0.0, 1e-12) << x;
    EXPECT_NEAR(s.distance(x - 0.6 * d, y + 0.8 * d), std::fabs(d), 1e-12) << x << " " << d;
  }
}

TEST(SingularSet, RelabellingTheBeaconsChangesNoDistance) {
  for (const planar::Beacons& beacons : {kOnCircle, kOnLine}) {
    std::array<int, 3> order = {0, 1, 2};
    const SingularSet reference(beacons);
    do {
      const SingularSet s({beacons[order[0]], beacons[order[1]], beacons[order[2]]});
      std::mt19937_64 rng(16);
      std::uniform_real_distribution<double> coordinate(-50.0, 150.0);
      for (int t = 0; t < 100; ++t) {
        const double x = coordinate(rng), y = coordinate(rng);
        EXPECT_EQ(s.distance(x, y), reference.distance(x, y));
      }
    } while (std::next_permutation(order.begin(), order.end()));
  }
}

TEST(SingularSet, TheStudysConfigurationsAreTwoCirclesAndThreeLines) {
  int lines = 0;
  for (const StudyConfiguration& c : kStudyConfigurations) {
    const SingularSet s(c.beacons);
    lines += s.is_line() ? 1 : 0;
    for (const planar::Point2& b : c.beacons) EXPECT_NEAR(s.distance(b.x, b.y), 0.0, 1e-12);
  }
  EXPECT_EQ(lines, 3);
}

}  // namespace
}  // namespace setloc::sim
