// The simulate2d study without its pictures: the grid, the headings, the zones, and
// the errors of exact and rounded bearings.
#include "setloc/sim/simulate2d.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "setloc/sim/singular_set.hpp"

namespace setloc::sim {
namespace {

TEST(Simulate2d, PointsPerSideForgiveTheStepsRounding) {
  EXPECT_EQ(points_per_side({.step = 0.1, .side = 100.0}), 1001);
  EXPECT_EQ(points_per_side({.step = 0.5, .side = 100.0}), 201);
  EXPECT_EQ(points_per_side({.step = 3.0, .side = 100.0}), 34);
  EXPECT_EQ(points_per_side({.step = 0.3, .side = 0.9}), 4);
}

TEST(Simulate2d, HeadingsAreSeededAndInMinusPiToPi) {
  double lowest = 0.0, highest = 0.0;
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const double h = heading_of(1, i);
    ASSERT_GT(h, -std::numbers::pi);
    ASSERT_LE(h, std::numbers::pi);
    ASSERT_EQ(h, heading_of(1, i));
    lowest = std::min(lowest, h);
    highest = std::max(highest, h);
  }
  EXPECT_LT(lowest, -3.1);
  EXPECT_GT(highest, 3.1);
  EXPECT_NE(heading_of(1, 5), heading_of(2, 5));
}

TEST(Simulate2d, ZonesAreTheDistancesToTheSingularSet) {
  const Simulate2dOptions o{.step = 2.0};
  const auto maps = simulate2d(o);
  for (std::size_t c = 0; c < maps.size(); ++c) {
    const SingularSet singular(kStudyConfigurations[c].beacons);
    const ErrorMaps& m = maps[c];
    ASSERT_EQ(m.n, 51);
    ASSERT_EQ(m.zone.size(), 51u * 51u);
    for (int j = 0; j < m.n; ++j) {
      for (int i = 0; i < m.n; ++i) {
        const double d = singular.distance(i * o.step, j * o.step);
        int expected = d <= kNearFraction * o.side ? kNear
                       : d > kFarFraction * o.side ? kFar
                                                   : kBetween;
        if (singular.is_line()) {
          // The line 3x - 4y + 50 = 0 and the grid points (2i, 2j): 5 d = |3x - 4y + 50| exactly,
          // the points at distance exactly 2 near, exactly 10 not far.
          const long long five_d = std::llabs(3LL * i * 2 - 4LL * j * 2 + 50);
          expected = five_d <= 10 ? kNear : five_d > 50 ? kFar : kBetween;
        }
        ASSERT_EQ(m.zone[static_cast<std::size_t>(j * m.n + i)], expected)
            << c << " " << i << " " << j;
      }
    }
  }
}

TEST(Simulate2d, ExactBearingsGiveTheTruePoseAwayFromTheSingularSet) {
  const auto maps = simulate2d({.step = 2.5, .resolution_deg = 0.0});
  for (const ErrorMaps& m : maps) {
    std::size_t far = 0;
    for (std::size_t k = 0; k < m.zone.size(); ++k) {
      if (m.zone[k] != kFar) continue;
      ++far;
      ASSERT_FALSE(std::isnan(m.position[k])) << k;
      EXPECT_LT(m.position[k], 1e-8f) << k;
      EXPECT_LT(m.orientation_deg[k], 1e-8f) << k;
    }
    EXPECT_GT(far, m.zone.size() / 4);
  }
}

TEST(Simulate2d, AOneDegreeGoniometerGivesErrorsOfItsOwnOrderFarFromTheSingularSet) {
  const auto maps = simulate2d({.step = 2.5, .resolution_deg = 1.0});
  for (std::size_t c = 0; c < maps.size(); ++c) {
    const auto s = zone_statistics(maps[c].orientation_deg, maps[c].zone, 99.0);
    const ErrorStatistics& far = s[2];
    // Bearings off by at most 0.5 degree move the heading by about as much far from the
    // singular set, never by nothing in every point.
    EXPECT_GT(far.median, 0.01) << kStudyConfigurations[c].name;
    EXPECT_LT(far.median, 2.0) << kStudyConfigurations[c].name;
  }
}

TEST(Simulate2d, TheMapsAreTheSameForAnyThreadCount) {
  const Simulate2dOptions o{.step = 4.0, .seed = 3};
  const auto many = simulate2d(o);
  const tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const auto single = simulate2d(o);
  const auto same = [](float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (std::size_t c = 0; c < many.size(); ++c) {
    ASSERT_EQ(many[c].zone, single[c].zone);
    for (std::size_t k = 0; k < many[c].position.size(); ++k) {
      ASSERT_TRUE(same(many[c].position[k], single[c].position[k])) << c << " " << k;
      ASSERT_TRUE(same(many[c].orientation_deg[k], single[c].orientation_deg[k])) << c << " " << k;
    }
  }
}

}  // namespace
}  // namespace setloc::sim
