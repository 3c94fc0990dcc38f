// The cubic solver of P3P (src/p3p/cubic.hpp) on its own: seeded cubics with known roots.
#include "cubic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace setloc::p3p_detail {
namespace {

TEST(Cubic, ThreeRealRootsAreFoundToNearRoundingLevel) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  int worst_misses = 0;
  for (int n = 0; n < 100000; ++n) {
    std::array<double, 3> r = {u(rng), u(rng), u(rng)};
    std::sort(r.begin(), r.end());
    if (r[1] - r[0] < 1e-3 || r[2] - r[1] < 1e-3) continue;  // well separated
    // (x - r0)(x - r1)(x - r2) = x³ + a x² + b x + c
    const double a = -(r[0] + r[1] + r[2]);
    const double b = r[0] * r[1] + r[1] * r[2] + r[2] * r[0];
    const double c = -r[0] * r[1] * r[2];
    std::array<double, 3> got{};
    ASSERT_EQ(real_cubic_roots(a, b, c, &got), 3) << n;
    std::sort(got.begin(), got.end());
    for (int k = 0; k < 3; ++k) {
      if (std::abs(got[k] - r[k]) > 1e-7 * (1.0 + std::abs(r[k]))) ++worst_misses;
    }
  }
  EXPECT_EQ(worst_misses, 0);
}

TEST(Cubic, OneRealRootWhenTheOtherTwoAreComplex) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int n = 0; n < 100000; ++n) {
    // (x - r)(x² + p x + q) with p² < 4 q
    const double r = u(rng), p = u(rng);
    const double q = 0.25 * p * p + 0.01 + std::abs(u(rng));
    const double a = p - r, b = q - r * p, c = -r * q;
    std::array<double, 3> got{};
    ASSERT_EQ(real_cubic_roots(a, b, c, &got), 1) << n;
    EXPECT_NEAR(got[0], r, 1e-8 * (1.0 + std::abs(r))) << n;
  }
}

TEST(Cubic, CubeRootMatchesLibmWithinAFewUlps) {
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> m(-1.0, 1.0);
  std::uniform_int_distribution<int> e(-1070, 1020);
  for (int n = 0; n < 200000; ++n) {
    const double x = std::ldexp(m(rng), e(rng));
    const double want = std::cbrt(x);
    EXPECT_NEAR(cube_root(x), want, 8 * std::numeric_limits<double>::epsilon() * std::abs(want))
        << x;
  }
  EXPECT_EQ(cube_root(0.0), 0.0);
  EXPECT_NEAR(cube_root(-8.0), -2.0, 1e-15);
}

}  // namespace
}  // namespace setloc::p3p_detail
