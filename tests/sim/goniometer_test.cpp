// The goniometer model of simulate2d: readings in [0, 2 pi], whole multiples of the
// resolution, off the true angle by at most half of it (seeded trials).
#include "setloc/sim/goniometer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "setloc/planar/fix.hpp"

namespace setloc::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Degrees lost in the two conversions between radians and degrees of angles below 720.
constexpr double kConversionDeg = 1e-12;

TEST(Goniometer, ErrorStaysWithinHalfTheResolutionOverSeededTrials) {
  for (const double rho : {1.0, 0.5, 0.1, 7.0}) {
    const Goniometer g(rho);
    std::mt19937_64 rng(20261217);
    std::uniform_real_distribution<double> angle(-2.0 * kPi, 2.0 * kPi);
    double worst = 0.0;
    for (int t = 0; t < 20000; ++t) {
      const double a = angle(rng);
      const double m = g.measure(a);
      ASSERT_GE(m, 0.0) << a;
      ASSERT_LE(m, 2.0 * kPi) << a;
      const double error_deg = std::fabs(planar::rad_to_deg(planar::wrap_angle(m - a)));
      ASSERT_LE(error_deg, rho / 2.0 + kConversionDeg) << "rho " << rho << ", angle " << a;
      worst = std::max(worst, error_deg);
      const double steps = planar::rad_to_deg(m) / rho;
      ASSERT_NEAR(steps, std::round(steps), 1e-9) << "rho " << rho << ", angle " << a;
    }
    // Uniform angles reach the bound: the worst of 20000 is within 1% of rho / 2.
    EXPECT_GT(worst, 0.49 * rho) << rho;
  }
}

TEST(Goniometer, ZeroResolutionReportsTheAngleExactlyInZeroTo2Pi) {
  const Goniometer g(0.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-2.0 * kPi, 2.0 * kPi);
  for (int t = 0; t < 10000; ++t) {
    const double a = angle(rng);
    const double m = g.measure(a);
    ASSERT_GE(m, 0.0);
    ASSERT_LT(m, 2.0 * kPi + 1e-15);
    ASSERT_LE(std::fabs(planar::wrap_angle(m - a)), 1e-14) << a;
  }
}

TEST(Goniometer, NegativeAnglesAreReportedAsTheirTurnComplement) {
  const Goniometer g(1.0);
  EXPECT_DOUBLE_EQ(planar::rad_to_deg(g.measure(planar::deg_to_rad(-90.2))), 270.0);
  EXPECT_DOUBLE_EQ(planar::rad_to_deg(g.measure(planar::deg_to_rad(10.4))), 10.0);
  EXPECT_DOUBLE_EQ(planar::rad_to_deg(g.measure(planar::deg_to_rad(359.8))), 360.0);
}

}  // namespace
}  // namespace setloc::sim
