// Esteves, Carvalho & Couto 2006, Section IV, step II: bearings rounded to whole degrees (a 1
// degree goniometer, errors within +-0.5 degree). GGT and ToTal solve the same three equations, so
// they must return the same fix up to rounding times the gain of the covariance; and both stay
// within the first-order error bound.
#include <gtest/gtest.h>

#include <random>

#include "planar_testing.hpp"

namespace setloc::planar::testing {
namespace {

TEST(RoundedBearings, GgtAndTotalGiveTheSameFix) {
  std::mt19937_64 rng(1991);
  for (const Configuration& c : kConfigurations) {
    const Beacons& b = c.beacons;
    const double s = scene_scale(b);
    int tested = 0;
    for (int n = 0; n < 20000; ++n) {
      const Pose p = random_pose(rng, 0.0, 100.0);
      const Bearings exact = exact_bearings(b, p);
      const Bearings z = rounded_to_degrees(exact);
      // The rounding error as a vector, and what it does to first order:
      // |delta pose| <= gain * |delta z| (gain = largest singular value of
      // the rows of H^-1, from fix_covariance with sigma = 1).
      double dz2 = 0.0;
      for (int k = 0; k < 3; ++k) dz2 += std::pow(wrap_angle(z[k] - exact[k]), 2);
      const double dz = std::sqrt(dz2);
      const Gains g = gains(b, p.x, p.y);
      // Away from singularities: where the first-order bound is small. Closer
      // in, rounded bearings may have no exact pose at all (the circles meet
      // off the arcs they ask for) and the solvers then differ by pi in heading.
      if (!(g.position * deg_to_rad(0.5) * std::sqrt(3.0) < 0.02 * s &&
            g.heading * deg_to_rad(0.5) * std::sqrt(3.0) < 0.02) ||
          distance_to_nearest_beacon(b, p.x, p.y) < 0.01 * s) {
        continue;
      }
      ++tested;
      const Fix f = ggt(b, z, {});
      const Fix t = total(b, z, {});
      ASSERT_EQ(f.status, FixStatus::kOk) << c.name << " n=" << n;
      ASSERT_EQ(t.status, FixStatus::kOk) << c.name << " n=" << n;
      // Same fix: rounding inside the solvers (~1e-15 rad) times the gain.
      const Gains gf = gains(b, f.x, f.y);
      EXPECT_LE(std::hypot(f.x - t.x, f.y - t.y), 1e-9 * s + 1e-12 * gf.position)
          << c.name << " n=" << n;
      EXPECT_LE(angle_error(f.theta, t.theta), 1e-9 + 1e-12 * gf.heading) << c.name << " n=" << n;
      // Within the (doubled, for the second-order terms) first-order bound.
      EXPECT_LE(position_error(f, p), 2.0 * g.position * dz + 1e-9 * s) << c.name << " n=" << n;
      EXPECT_LE(angle_error(f.theta, p.theta), 2.0 * g.heading * dz + 1e-9) << c.name << " n=" << n;
      if (HasFailure()) return;
    }
    EXPECT_GT(tested, 2000) << c.name;
  }
}

}  // namespace
}  // namespace setloc::planar::testing
