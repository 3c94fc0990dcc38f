// Where no unique fix exists every solver says kSingular, for bad input
// kInvalid, and neither ever leaves a NaN or an infinity in the fix.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "planar_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/planar/bearings_check.hpp"

namespace setloc::planar::testing {
namespace {

class Degenerate : public ::testing::TestWithParam<NamedSolver> {
 protected:
  Fix solve(const Beacons& b, const Bearings& z, const FixOptions& o = {}) const {
    return GetParam().solve(b, z, o);
  }
  static void expect_no_fix(const Fix& f, FixStatus status) {
    EXPECT_EQ(f.status, status);
    EXPECT_TRUE(all_finite(f));
    EXPECT_EQ(f.x, 0.0);
    EXPECT_EQ(f.y, 0.0);
    EXPECT_EQ(f.theta, 0.0);
    EXPECT_EQ(f.reliability, 0.0);
  }
};

TEST_P(Degenerate, TheRobotOnTheCircleThroughTheBeaconsIsSingular) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const Configuration& c : {kConfigurations[0], kConfigurations[1]}) {
    const Circle k = circumcircle(c.beacons);
    for (int n = 0; n < 500; ++n) {
      const double a = angle(rng);
      const Pose p{k.centre.x + k.radius * std::cos(a), k.centre.y + k.radius * std::sin(a),
                   angle(rng)};
      if (distance_to_nearest_beacon(c.beacons, p.x, p.y) < 1e-6 * scene_scale(c.beacons)) {
        continue;
      }
      expect_no_fix(solve(c.beacons, exact_bearings(c.beacons, p)), FixStatus::kSingular);
      if (HasFailure()) return;
    }
  }
}

TEST_P(Degenerate, TheRobotOnTheLineOfCollinearBeaconsIsSingular) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> along(-3.0, 4.0);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  for (const Configuration& c : kConfigurations) {
    if (!c.collinear) continue;
    const Beacons& b = c.beacons;
    for (int n = 0; n < 500; ++n) {
      const double t = along(rng);
      const Pose p{b[0].x + t * (b[2].x - b[0].x), b[0].y + t * (b[2].y - b[0].y), heading(rng)};
      if (distance_to_nearest_beacon(b, p.x, p.y) < 1e-6 * scene_scale(b)) continue;
      expect_no_fix(solve(b, exact_bearings(b, p)), FixStatus::kSingular);
      if (HasFailure()) return;
    }
  }
}

TEST_P(Degenerate, TheRobotOnABeaconIsSingular) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  for (const Configuration& c : kConfigurations) {
    for (int i = 0; i < 3; ++i) {
      for (int n = 0; n < 50; ++n) {
        // atan2(0, 0) = 0 makes the bearing of the beacon underfoot arbitrary.
        const Pose p{c.beacons[i].x, c.beacons[i].y, heading(rng)};
        expect_no_fix(solve(c.beacons, exact_bearings(c.beacons, p)), FixStatus::kSingular);
        Bearings z = exact_bearings(c.beacons, p);
        z[i] = heading(rng);
        expect_no_fix(solve(c.beacons, z), FixStatus::kSingular);
        if (HasFailure()) return;
      }
    }
  }
}

TEST_P(Degenerate, CloseToButOffTheSingularSetTheFixIsStillGood) {
  // At 1e-6 S from the circle the fix is well inside the tolerances:
  // error ~ eps S / d (docs/planar.md).
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const Beacons& b = kConfigurations[0].beacons;
  const Circle k = circumcircle(b);
  const double s = scene_scale(b);
  for (int n = 0; n < 500; ++n) {
    const double a = angle(rng);
    const double r = k.radius + (n % 2 == 0 ? 1e-6 : -1e-6) * s;
    const Pose p{k.centre.x + r * std::cos(a), k.centre.y + r * std::sin(a), angle(rng)};
    if (distance_to_nearest_beacon(b, p.x, p.y) < 1e-2 * s) continue;
    const Fix f = solve(b, exact_bearings(b, p));
    ASSERT_EQ(f.status, FixStatus::kOk);
    EXPECT_LE(position_error(f, p), 1e-8 * s);
    EXPECT_LE(angle_error(f.theta, p.theta), 1e-8);
  }
}

TEST_P(Degenerate, CoincidentBeaconsAreInvalid) {
  const Bearings z = {0.1, 1.2, 2.3};
  expect_no_fix(solve({{{1.0, 2.0}, {1.0, 2.0}, {5.0, 7.0}}}, z), FixStatus::kInvalid);
  expect_no_fix(solve({{{1.0, 2.0}, {5.0, 7.0}, {5.0, 7.0}}}, z), FixStatus::kInvalid);
  expect_no_fix(solve({{{5.0, 7.0}, {1.0, 2.0}, {5.0, 7.0}}}, z), FixStatus::kInvalid);
  expect_no_fix(solve({{{3.0, 3.0}, {3.0, 3.0}, {3.0, 3.0}}}, z), FixStatus::kInvalid);
  // Closer than coincident_tolerance * S counts as coincident.
  expect_no_fix(solve({{{1.0, 2.0}, {1.0 + 1e-13, 2.0}, {5.0, 7.0}}}, z), FixStatus::kInvalid);
}

TEST_P(Degenerate, NotANumberOrAnInfinityAnywhereIsInvalid) {
  const Beacons b = kConfigurations[0].beacons;
  const Bearings z = exact_bearings(b, {40.0, 45.0, 0.3});
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    for (int k = 0; k < 3; ++k) {
      Bearings zb = z;
      zb[k] = bad;
      expect_no_fix(solve(b, zb), FixStatus::kInvalid);
      Beacons bx = b;
      bx[k].x = bad;
      expect_no_fix(solve(bx, z), FixStatus::kInvalid);
      Beacons by = b;
      by[k].y = bad;
      expect_no_fix(solve(by, z), FixStatus::kInvalid);
    }
  }
  // Finite coordinates whose differences overflow are no scene either.
  expect_no_fix(solve({{{-1e308, 0.0}, {1e308, 0.0}, {0.0, 1e308}}}, z), FixStatus::kInvalid);
}

TEST_P(Degenerate, StatusesDoNotDependOnTheUnitsOrTheOrigin) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const Configuration& c = kConfigurations[0];
  const Circle k = circumcircle(c.beacons);
  for (const double unit : {1e-9, 1e-3, 1.0, 1e3, 1e9}) {
    // An origin 100 scene sizes away: coordinates keep 14 digits of the scene.
    for (const double origin : {0.0, 1e4 * unit}) {
      Beacons b{};
      for (int i = 0; i < 3; ++i) {
        b[i] = {origin + unit * c.beacons[i].x, origin + unit * c.beacons[i].y};
      }
      const double a = angle(rng);
      const Pose on{origin + unit * (k.centre.x + k.radius * std::cos(a)),
                    origin + unit * (k.centre.y + k.radius * std::sin(a)), 0.5};
      const Fix singular = solve(b, exact_bearings(b, on));
      EXPECT_EQ(singular.status, FixStatus::kSingular) << "unit " << unit << " origin " << origin;
      const Pose inside{origin + unit * 45.0, origin + unit * 40.0, -0.5};
      const Fix f = solve(b, exact_bearings(b, inside));
      ASSERT_EQ(f.status, FixStatus::kOk) << "unit " << unit << " origin " << origin;
      EXPECT_LE(position_error(f, inside), 1e-9 * scene_scale(b));
      EXPECT_NEAR(f.reliability * unit * unit,
                  solve(c.beacons, exact_bearings(c.beacons, {45.0, 40.0, -0.5})).reliability,
                  1e-6 * f.reliability * unit * unit);
    }
  }
}

TEST_P(Degenerate, ALargerSingularToleranceWidensTheSingularBand) {
  const Beacons& b = kConfigurations[0].beacons;
  const Circle k = circumcircle(b);
  const Pose p{k.centre.x, k.centre.y - k.radius + 1e-3, 0.0};  // 1e-3 from the circle
  EXPECT_EQ(solve(b, exact_bearings(b, p)).status, FixStatus::kOk);
  FixOptions wide;
  wide.singular_tolerance = 1e-2;
  expect_no_fix(solve(b, exact_bearings(b, p), wide), FixStatus::kSingular);
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, Degenerate, ::testing::ValuesIn(kSolvers),
                         [](const ::testing::TestParamInfo<NamedSolver>& info) {
                           return std::string(info.param.name);
                         });

TEST(FixStatus, HasItsNameAsAString) {
  EXPECT_STREQ(to_string(FixStatus::kOk), "ok");
  EXPECT_STREQ(to_string(FixStatus::kSingular), "singular");
  EXPECT_STREQ(to_string(FixStatus::kInvalid), "invalid");
}

TEST(WrapAngle, BringsAnglesIntoTheHalfOpenTurn) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(3.0 * kPi), kPi);
  EXPECT_EQ(wrap_angle(-3.0 * kPi), kPi);
  EXPECT_EQ(wrap_angle(std::nextafter(3.0 * kPi, 0.0)), std::nextafter(3.0 * kPi, 0.0) - 2.0 * kPi);
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_NEAR(wrap_angle(-0.5 - 4.0 * kPi), -0.5, 1e-14);
  EXPECT_NEAR(wrap_angle(1e6), std::remainder(1e6, 2.0 * kPi), 1e-15);
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> any(-1e3, 1e3);
  for (int n = 0; n < 100000; ++n) {
    const double a = any(rng);
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi);
    ASSERT_LE(w, kPi);
    ASSERT_NEAR(std::sin(w), std::sin(a), 1e-12);
    ASSERT_NEAR(std::cos(w), std::cos(a), 1e-12);
  }
}

TEST(Degrees, ConvertBothWays) {
  EXPECT_EQ(deg_to_rad(180.0), kPi);
  EXPECT_EQ(rad_to_deg(kPi), 180.0);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(37.0)), 37.0, 1e-13);
}

// What `setloc triangulate` and the Python module call a row without a fix: bearings that the
// fix reproduces only half a turn off.
TEST(UnseenBearing, NoneForTheBearingsOfThePoseAndTheFlippedBeaconOtherwise) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> small(-0.45 * kPi, 0.45 * kPi);
  for (const Configuration& c : kConfigurations) {
    for (int n = 0; n < 2000; ++n) {
      const Pose p = random_pose(rng, 0.0, 100.0);
      if (distance_to_nearest_beacon(c.beacons, p.x, p.y) < 1e-3) continue;
      const Fix fix{FixStatus::kOk, p.x, p.y, p.theta, 0.0};
      Bearings z = exact_bearings(c.beacons, p);
      for (double& l : z) l = std::fmod(l, 2.0 * kPi);
      ASSERT_EQ(unseen_bearing(c.beacons, fix, z), -1) << c.name;
      ASSERT_EQ(unseen_bearing(c.beacons, fix, add_turns(z, rng)), -1) << c.name;
      for (int k = 0; k < 3; ++k) {
        Bearings flipped = z;
        flipped[k] += kPi;
        ASSERT_EQ(unseen_bearing(c.beacons, fix, flipped), k) << c.name << " beacon " << k;
      }
      // Beacon 1 is compared in full: a heading off by less than a quarter turn is seen, by
      // more is not.
      const double d = small(rng);
      const Bearings off = {z[0] + d, z[1] + d, z[2] + d};
      ASSERT_EQ(unseen_bearing(c.beacons, fix, off), -1) << c.name;
      const Bearings far_off = {z[0] + d + kPi, z[1] + d + kPi, z[2] + d + kPi};
      ASSERT_EQ(unseen_bearing(c.beacons, fix, far_off), 0) << c.name;
      // Bearings far beyond a turn are brought back, not looped over.
      Bearings far = z;
      far[1] += 2.0 * kPi * 1e12;
      ASSERT_EQ(unseen_bearing(c.beacons, fix, far), -1) << c.name;
    }
  }
}

TEST(UnseenBearing, TheSolversFixOfBearingsNoPoseGivesIsCaught) {
  // The command's example: from the fix of 0, 200, 100 degrees, beacon 3 is at 280 degrees.
  const Beacons b = {{{0.0, 0.0}, {30.0, 0.0}, {15.0, 20.0}}};
  const Bearings z = {deg_to_rad(0.0), deg_to_rad(200.0), deg_to_rad(100.0)};
  for (const NamedSolver& s : kSolvers) {
    const Fix f = s.solve(b, z, {});
    ASSERT_EQ(f.status, FixStatus::kOk) << s.name;
    EXPECT_EQ(unseen_bearing(b, f, z), 2) << s.name;
    EXPECT_NEAR(std::remainder(bearing_from_fix(b, f, 2) - deg_to_rad(280.0), 2.0 * kPi), 0.0, 1e-9)
        << s.name;
  }
}

std::string check_beacons_message(const Beacons& b) {
  try {
    check_beacons(b, "--beacons");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(CheckBeacons, AcceptsTheConfigurationsAndNamesWhatIsWrongOtherwise) {
  for (const Configuration& c : kConfigurations) EXPECT_EQ(check_beacons_message(c.beacons), "");
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(check_beacons_message({{{0.0, 0.0}, {30.0, 0.0}, {nan, 20.0}}}),
            "--beacons: beacon 3 (nan, 20) has a coordinate that is not finite");
  EXPECT_EQ(check_beacons_message({{{0.0, -inf}, {30.0, 0.0}, {15.0, 20.0}}}),
            "--beacons: beacon 1 (0, -inf) has a coordinate that is not finite");
  EXPECT_EQ(check_beacons_message({{{0.0, 0.0}, {30.0, 0.0}, {30.0, 0.0}}}),
            "--beacons: beacons 2 and 3 coincide");
  EXPECT_EQ(check_beacons_message({{{1e308, 0.0}, {-1e308, 0.0}, {0.0, 1e308}}}),
            "--beacons: beacons 1 and 2 are farther apart than a double can hold");
  EXPECT_EQ(check_beacons_message({{{0.0, 0.0}, {1e200, 0.0}, {0.0, 1e200}}}),
            "--beacons: the largest distance between two beacons is 1.41e+200; it must be "
            "between 1e-30 and 1e+30 (the solvers compute its sixth power)");
  EXPECT_EQ(check_beacons_message({{{0.0, 0.0}, {1e-31, 0.0}, {0.0, 1e-31}}}).substr(0, 56),
            "--beacons: the largest distance between two beacons is 1");
  EXPECT_EQ(check_beacons_message({{{0.0, 0.0}, {1e-13, 0.0}, {0.0, 1.0}}}),
            "--beacons: beacons 1 and 2 are 1e-13 apart, less than 1e-12 times the largest "
            "distance between two beacons (1): they nearly coincide");
  EXPECT_EQ(kMinBeaconScale, 1e-30);
  EXPECT_EQ(kMaxBeaconScale, 1e30);
}

}  // namespace
}  // namespace setloc::planar::testing
