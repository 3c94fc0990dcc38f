// bearing_jacobian against central differences, fix_covariance against the
// Monte-Carlo covariance of the solvers under small seeded Gaussian noise.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include <Eigen/Cholesky>

#include "planar_testing.hpp"

namespace setloc::planar::testing {
namespace {

TEST(BearingJacobian, MatchesCentralDifferences) {
  std::mt19937_64 rng(10);
  for (const Configuration& c : kConfigurations) {
    const Beacons& b = c.beacons;
    for (int n = 0; n < 500; ++n) {
      const Pose p = random_pose(rng, -50.0, 150.0);
      if (distance_to_nearest_beacon(b, p.x, p.y) < 1.0) continue;
      const Eigen::Matrix3d h = bearing_jacobian(b, p.x, p.y);
      const double step[3] = {1e-5, 1e-5, 1e-5};
      for (int j = 0; j < 3; ++j) {
        Pose plus = p, minus = p;
        (j == 0 ? plus.x : j == 1 ? plus.y : plus.theta) += step[j];
        (j == 0 ? minus.x : j == 1 ? minus.y : minus.theta) -= step[j];
        const Bearings zp = exact_bearings(b, plus), zm = exact_bearings(b, minus);
        for (int i = 0; i < 3; ++i) {
          const double fd = wrap_angle(zp[i] - zm[i]) / (2.0 * step[j]);
          ASSERT_NEAR(h(i, j), fd, 1e-6 * std::max(1.0, std::fabs(fd)))
              << c.name << " row " << i << " column " << j;
        }
      }
    }
  }
}

struct Moments {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

Moments monte_carlo(Solver solve, const Beacons& b, const Pose& p, double sigma, int samples,
                    std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, sigma);
  const Bearings exact = exact_bearings(b, p);
  Moments m;
  for (int n = 0; n < samples; ++n) {
    Bearings z = exact;
    for (double& v : z) v += noise(rng);
    const Fix f = solve(b, z, {});
    EXPECT_EQ(f.status, FixStatus::kOk);
    const Eigen::Vector3d e(f.x - p.x, f.y - p.y, wrap_angle(f.theta - p.theta));
    m.mean += e;
    m.covariance += e * e.transpose();
  }
  m.mean /= samples;
  m.covariance = m.covariance / samples - m.mean * m.mean.transpose();
  return m;
}

TEST(FixCovariance, MatchesTheMonteCarloCovarianceOfTheSolvers) {
  constexpr double kSigma = 1e-4;  // rad: small enough for first order
  constexpr int kSamples = 20000;  // sampling error of a variance ~ sqrt(2/N) = 1%
  std::mt19937_64 rng(2004);
  const Beacons& b = kConfigurations[0].beacons;
  for (const Pose& p : {Pose{45.0, 40.0, 0.2}, Pose{10.0, 90.0, -2.0}, Pose{95.0, 5.0, 3.0},
                        Pose{50.0, 25.0, 1.0}}) {
    const auto predicted = fix_covariance(b, p.x, p.y, kSigma);
    ASSERT_TRUE(predicted.has_value());
    for (const NamedSolver& s : {kSolvers[0], kSolvers[2]}) {
      const Moments m = monte_carlo(s.solve, b, p, kSigma, kSamples, rng);
      for (int i = 0; i < 3; ++i) {
        const double sd = std::sqrt((*predicted)(i, i));
        EXPECT_LE(std::fabs(m.mean(i)), 5.0 * sd / std::sqrt(kSamples) + 0.01 * sd)
            << s.name << " bias in " << i;
        for (int j = 0; j < 3; ++j) {
          const double scale = std::sqrt((*predicted)(i, i) * (*predicted)(j, j));
          EXPECT_NEAR(m.covariance(i, j), (*predicted)(i, j), 0.05 * scale)
              << s.name << " at (" << p.x << ", " << p.y << ") element " << i << j;
        }
      }
    }
  }
}

TEST(FixCovariance, IsSymmetricPositiveDefiniteAndScalesWithSigmaSquared) {
  std::mt19937_64 rng(3);
  const Beacons& b = kConfigurations[1].beacons;
  for (int n = 0; n < 200; ++n) {
    const Pose p = random_pose(rng, 0.0, 100.0);
    if (distance_to_singular_set(kConfigurations[1], p.x, p.y) < 1.0) continue;
    const auto c1 = fix_covariance(b, p.x, p.y, 1e-3);
    const auto c2 = fix_covariance(b, p.x, p.y, 2e-3);
    ASSERT_TRUE(c1 && c2);
    EXPECT_LE((*c1 - c1->transpose()).norm(), 1e-12 * c1->norm());
    EXPECT_EQ(Eigen::LLT<Eigen::Matrix3d>(*c1).info(), Eigen::Success);
    EXPECT_LE((*c2 - 4.0 * *c1).norm(), 1e-12 * c2->norm());
    // Kelly's eq. 10 as written, (H^T C_z^-1 H)^-1.
    const Eigen::Matrix3d h = bearing_jacobian(b, p.x, p.y);
    const Eigen::Matrix3d kelly = (h.transpose() * h / 1e-6).inverse();
    EXPECT_LE((kelly - *c1).norm(), 1e-8 * c1->norm());
  }
}

TEST(FixCovariance, IsEmptyWhereTheSolversFindNoFix) {
  const Configuration& c = kConfigurations[0];
  const Circle k = circumcircle(c.beacons);
  EXPECT_FALSE(fix_covariance(c.beacons, k.centre.x, k.centre.y - k.radius, 1e-3));
  for (const Point2& p : c.beacons) EXPECT_FALSE(fix_covariance(c.beacons, p.x, p.y, 1e-3));
  const Beacons& line = kConfigurations[2].beacons;
  EXPECT_FALSE(fix_covariance(line, 30.0, 35.0, 1e-3));  // on y = 20 + 0.75 (x - 10)
  EXPECT_TRUE(fix_covariance(line, 30.0, 36.0, 1e-3));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fix_covariance(c.beacons, nan, 1.0, 1e-3));
  EXPECT_FALSE(fix_covariance(c.beacons, 40.0, 45.0, -1e-3));
  EXPECT_FALSE(fix_covariance(c.beacons, 40.0, 45.0, nan));
  EXPECT_TRUE(fix_covariance(c.beacons, 40.0, 45.0, 0.0));
}

}  // namespace
}  // namespace setloc::planar::testing
