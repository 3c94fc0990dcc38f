// ToTal's special cases: an infinite cotangent (robot on a line through two
// beacons) replaced by kCotMax, the line 2-3 where the paper's D would cancel,
// and its reliability 1/|D| against GGT's |sin sin sin| / |W|^2.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "planar_testing.hpp"

namespace setloc::planar::testing {
namespace {

// Bearings of a pose on the line through beacons i and j, with lambda_j -
// lambda_i exactly 0 (outside the segment) or pi (inside), so that cot is
// infinite or as large as rounding makes it.
TEST(Total, TheRobotOnALineThroughTwoBeaconsIsSolved) {
  std::mt19937_64 rng(2014);
  std::uniform_real_distribution<double> along(-2.0, 3.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  for (const Configuration& c : {kConfigurations[0], kConfigurations[1]}) {
    const Beacons& b = c.beacons;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      for (int n = 0; n < 200; ++n) {
        const double t = along(rng);
        const Pose p{b[i].x + t * (b[j].x - b[i].x), b[i].y + t * (b[j].y - b[i].y), heading(rng)};
        if (distance_to_nearest_beacon(b, p.x, p.y) < 1e-3 * scene_scale(b) ||
            distance_to_singular_set(c, p.x, p.y) < 1e-3 * scene_scale(b)) {
          continue;
        }
        Bearings z = exact_bearings(b, p);
        z[j] = z[i] + (t > 0.0 && t < 1.0 ? kPi : 0.0);
        for (const NamedSolver& s : kSolvers) {
          const Fix f = s.solve(b, z, {});
          ASSERT_EQ(f.status, FixStatus::kOk) << s.name << " line " << i << j << " t=" << t;
          EXPECT_LE(position_error(f, p), 1e-9 * scene_scale(b))
              << s.name << " line " << i << j << " t=" << t;
          EXPECT_LE(angle_error(f.theta, p.theta), 1e-9)
              << s.name << " line " << i << j << " t=" << t;
        }
        if (HasFailure()) return;
      }
    }
  }
}

TEST(Total, PosesNearTheLineThroughBeacons2And3KeepTheirDigits) {
  // The paper's D pivots on the centre c23', whose T23^2 terms cancel here.
  const Beacons& b = kConfigurations[0].beacons;
  const double s = scene_scale(b);
  for (const double offset : {1e-3, 1e-6, 1e-9, 1e-12, 0.0}) {
    for (const double t : {-1.5, 0.3, 0.7, 2.0}) {
      const double dx = b[2].x - b[1].x, dy = b[2].y - b[1].y;
      const Pose p{b[1].x + t * dx - offset * dy, b[1].y + t * dy + offset * dx, 0.4};
      const Fix f = total(b, exact_bearings(b, p), {});
      ASSERT_EQ(f.status, FixStatus::kOk) << "offset " << offset << " t=" << t;
      EXPECT_LE(position_error(f, p), 1e-9 * s) << "offset " << offset << " t=" << t;
      EXPECT_LE(angle_error(f.theta, p.theta), 1e-9) << "offset " << offset << " t=" << t;
    }
  }
}

// Far away every cotangent is large, and the paper's D cancels T^2 S^2 terms that carry the
// rounding of the bearing differences: at r = 3e5 S the fix was 1e-4 r off (GGT: 1e-10). With
// D expanded there, ToTal keeps GGT's digits, and a fix on a robot beyond 1e12 S is singular.
TEST(Total, FarAwayPosesKeepTheDigitsOfGgt) {
  std::mt19937_64 rng(300000);
  std::uniform_real_distribution<double> direction(-kPi, kPi);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  for (const Configuration& c : {kConfigurations[0], kConfigurations[1]}) {
    const Beacons& b = c.beacons;
    const double s = scene_scale(b);
    std::vector<Bearings> all;
    std::vector<Fix> singles;
    for (const double range : {1e2, 1e3, 1e4, 1e5, 1e6}) {
      double worst_total = 0.0, worst_ggt = 0.0;
      for (int n = 0; n < 500; ++n) {
        const double a = direction(rng);
        const Pose p{50.0 + range * s * std::cos(a), 50.0 + range * s * std::sin(a), heading(rng)};
        const Bearings z = add_turns(exact_bearings(b, p), rng);
        const Fix f = total(b, z, {}), g = ggt(b, z, {});
        all.push_back(z);
        singles.push_back(f);
        if (g.status != FixStatus::kOk) continue;  // |W| below the tolerance
        ASSERT_EQ(f.status, FixStatus::kOk) << c.name << " r/S " << range << " n " << n;
        worst_total = std::max(worst_total, position_error(f, p) / (range * s));
        worst_ggt = std::max(worst_ggt, position_error(g, p) / (range * s));
      }
      // Rounding of the bearings (up to 3 turns added) alone moves a fix by ~1e-14 r / S relative.
      EXPECT_LE(worst_total, 4.0 * worst_ggt + 1e-13) << c.name << " r/S " << range;
      EXPECT_LE(worst_total, 1e-13 * range) << c.name << " r/S " << range;
    }
    // The batch's lanes take the same form of D: the same bits.
    std::vector<Fix> batch(all.size());
    total_batch(b, all, batch, {});
    for (std::size_t n = 0; n < all.size(); ++n) {
      ASSERT_EQ(batch[n].status, singles[n].status) << c.name << " fix " << n;
      EXPECT_EQ(std::bit_cast<std::uint64_t>(batch[n].x),
                std::bit_cast<std::uint64_t>(singles[n].x));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(batch[n].y),
                std::bit_cast<std::uint64_t>(singles[n].y));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(batch[n].theta),
                std::bit_cast<std::uint64_t>(singles[n].theta));
    }
  }
  for (const Configuration& c : kConfigurations) {
    const Pose p{1e13 * scene_scale(c.beacons), 3e12 * scene_scale(c.beacons), 0.3};
    EXPECT_EQ(total(c.beacons, exact_bearings(c.beacons, p), {}).status, FixStatus::kSingular)
        << c.name;
  }
}

// Every bearing difference a whole or half turn: the robot would be on the three lines through
// the beacons at once, which no pose is (or, for collinear beacons, on their line): singular.
// The paper's D of the clamped cotangents came out large, and ToTal gave a fix.
TEST(Total, BearingsAllAlongOneLineAreSingular) {
  for (const Configuration& c : kConfigurations) {
    for (const Bearings& degrees :
         {Bearings{0.0, 180.0, 0.0}, Bearings{90.0, 270.0, 90.0}, Bearings{450.0, 450.0, -270.0},
          Bearings{720.0, 540.0, 360.0}, Bearings{0.0, 0.0, 180.0}, Bearings{30.0, 30.0, 30.0}}) {
      Bearings z{};
      for (int i = 0; i < 3; ++i) z[i] = deg_to_rad(std::fmod(degrees[i], 360.0));
      for (const NamedSolver& s : {kSolvers[0], kSolvers[2]}) {
        EXPECT_EQ(s.solve(c.beacons, z, {}).status, FixStatus::kSingular)
            << s.name << " " << c.name << " " << degrees[0] << "," << degrees[1] << ","
            << degrees[2];
      }
    }
  }
}

TEST(Total, ReliabilityIsOneOverDAndMatchesGgts) {
  std::mt19937_64 rng(18);
  for (const Configuration& c : kConfigurations) {
    for (int n = 0; n < 2000; ++n) {
      const Pose p = random_pose(rng, 0.0, 100.0);
      if (distance_to_singular_set(c, p.x, p.y) < 1e-2 * scene_scale(c.beacons) ||
          distance_to_nearest_beacon(c.beacons, p.x, p.y) < 1e-2 * scene_scale(c.beacons)) {
        continue;
      }
      const Bearings z = exact_bearings(c.beacons, p);
      const Fix t = total(c.beacons, z, {});
      const Fix g = ggt(c.beacons, z, {});
      const Fix r = ggt_reference(c.beacons, z, {});
      ASSERT_EQ(t.status, FixStatus::kOk);
      EXPECT_GT(t.reliability, 0.0);
      EXPECT_NEAR(g.reliability, t.reliability, 1e-8 * t.reliability) << c.name;
      EXPECT_NEAR(r.reliability, t.reliability, 1e-8 * t.reliability) << c.name;
    }
  }
}

TEST(Total, ReliabilityGrowsTowardsTheSingularCircle) {
  const Beacons& b = kConfigurations[0].beacons;
  const Circle k = circumcircle(b);
  double previous = 0.0;
  for (const double d : {10.0, 1.0, 0.1, 0.01}) {
    const Pose p{k.centre.x, k.centre.y - k.radius + d, 0.0};
    const Fix f = total(b, exact_bearings(b, p), {});
    ASSERT_EQ(f.status, FixStatus::kOk);
    EXPECT_GT(f.reliability, 5.0 * previous) << "at distance " << d;
    previous = f.reliability;
  }
}

}  // namespace
}  // namespace setloc::planar::testing
