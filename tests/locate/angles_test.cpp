// Instrument conventions: hand-computed readings of beacons around a level
// sensor in every unit, sense and face; DDD.MMSS; datasheet sigmas; and the
// same scenes written in every convention giving the same candidates (bit for
// bit where the conversion is exact, containing ones otherwise).
#include "setloc/angles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/measurement.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

using testing::scaled;

// Whether [x] holds the real k pi / 2 + m 2 pi for some whole m.
bool holds_quarter_turns(const Interval& x, int k) {
  for (int m = -3; m <= 3; ++m) {
    if (x.intersects(Interval(k) * half_pi() + Interval(m) * two_pi())) return true;
  }
  return false;
}

struct UnitCase {
  AngleUnit unit;
  double quarter;  // a quarter turn in the unit (for dms: 90.0, which is 90 degrees)
};

// Readings are written from quarter-turn counts: hz = hz_zero -+ k quarter turns.
Reading reading_of(const UnitCase& u, const AngleConventions& c, int az_quarters,
                   double el_fraction_of_quarter, bool face_two) {
  const double q = u.quarter;
  double hz = c.horizontal == HorizontalSense::kCcw ? c.hz_zero + az_quarters * q
                                                    : c.hz_zero - az_quarters * q;
  double v = c.vertical == VerticalAngle::kZenith ? q - el_fraction_of_quarter * q
                                                  : el_fraction_of_quarter * q;
  if (face_two) {
    hz += 2 * q;
    v = c.vertical == VerticalAngle::kZenith ? 4 * q - v : (v >= 0 ? 2 * q - v : -2 * q - v);
  }
  return {hz, v};
}

TEST(AngleConventions, BeaconsAroundALevelSensorReadAsHandComputedInEveryUnitSenseAndFace) {
  const UnitCase units[] = {{AngleUnit::kDeg, 90.0},
                            {AngleUnit::kGon, 100.0},
                            {AngleUnit::kMil, 1600.0},
                            {AngleUnit::kDms, 90.0}};
  int checked = 0;
  for (const UnitCase& u : units) {
    for (HorizontalSense h : {HorizontalSense::kCcw, HorizontalSense::kCw}) {
      for (VerticalAngle va : {VerticalAngle::kElevation, VerticalAngle::kZenith}) {
        for (double zero : {0.0, u.quarter / 2.0}) {
          const AngleConventions c{u.unit, h, va, zero};
          // x axis, left, behind, right; at the sensor's height, half way up, half way down
          for (int k = 0; k < 4; ++k) {
            for (double el : {0.0, 0.5, -0.5}) {
              for (bool face_two : {false, true}) {
                const ReadingBox b = reading_box(reading_of(u, c, k, el, face_two), c);
                EXPECT_TRUE(holds_quarter_turns(b.azimuth, k))
                    << to_string(u.unit) << " k=" << k << " face II " << face_two << " "
                    << b.azimuth;
                const Interval want_el = Interval(el) * half_pi();
                EXPECT_TRUE(b.elevation.intersects(want_el)) << b.elevation;
                EXPECT_LT(b.azimuth.width(), 1e-12);
                EXPECT_LT(b.elevation.width(), 1e-12);
                ++checked;
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 4 * 2 * 2 * 2 * 4 * 3 * 2);
}

TEST(AngleConventions, TheIssuesLevelSensorCasesInGonClockwiseZenith) {
  const AngleConventions c{AngleUnit::kGon, HorizontalSense::kCw, VerticalAngle::kZenith, 37.5};
  // On the x axis at the sensor's height: Hz = hz_zero, V = 100 gon.
  ReadingBox b = reading_box({37.5, 100.0}, c);
  EXPECT_TRUE(b.azimuth.contains(0.0));
  EXPECT_TRUE(b.elevation.contains(0.0));
  // On its left: Hz = hz_zero - 100 gon, azimuth +90 degrees.
  b = reading_box({-62.5, 100.0}, c);
  EXPECT_TRUE(b.azimuth.intersects(half_pi()));
  b = reading_box({337.5, 100.0}, c);  // the same, written within [0, 400)
  EXPECT_TRUE(holds_quarter_turns(b.azimuth, 1));
  // On its right, above: Hz = hz_zero + 100, V = 50 gon: azimuth -90, elevation +45 degrees.
  b = reading_box({137.5, 50.0}, c);
  EXPECT_TRUE(holds_quarter_turns(b.azimuth, -1));
  EXPECT_TRUE(b.elevation.intersects(half_pi() * Interval(0.5)));
  // The same in face II: Hz + 200 gon, V = 400 - 50 gon.
  b = reading_box({337.5, 350.0}, c);
  EXPECT_TRUE(holds_quarter_turns(b.azimuth, -1));
  EXPECT_TRUE(b.elevation.intersects(half_pi() * Interval(0.5)));
}

TEST(AngleConventions, RadiansEncloseTheIrrationalQuarterTurns) {
  const AngleConventions c{AngleUnit::kRad, HorizontalSense::kCw, VerticalAngle::kZenith, 0.0};
  // pi/2 is not a double: the reading 1.5707963267948966 (the nearest) is within
  // half an ulp of the written decimal, which is within 1e-16 of pi/2.
  const ReadingBox b = reading_box({-1.5707963267948966, 1.5707963267948966}, c);
  EXPECT_TRUE(holds_quarter_turns(b.azimuth, 1)) << b.azimuth;
  EXPECT_LT(std::fabs(b.elevation.mid()), 1e-15);
  const ReadingBox f2 = reading_box({-1.5707963267948966 + 3.141592653589793, 4.71238898038469}, c);
  EXPECT_TRUE(holds_quarter_turns(f2.azimuth, 1)) << f2.azimuth;
  EXPECT_LT(std::fabs(f2.elevation.mid()), 1e-15);
}

TEST(AngleConventions, DmsReadsDegreesMinutesAndSeconds) {
  // 30.3030 is 30 deg 30 min 30 s = 30.508333... deg; 12.30 is 12.5 deg.
  const Interval a = angle_to_rad(30.3030, AngleUnit::kDms);
  const long double want = (30.0L + 30.0L / 60 + 30.0L / 3600) * 3.14159265358979323846264L / 180;
  EXPECT_LE(a.lo(), static_cast<double>(want) + 1e-17);
  EXPECT_GE(a.hi(), static_cast<double>(want) - 1e-17);
  EXPECT_LT(a.width(), 1e-14);
  EXPECT_TRUE(angle_to_rad(12.30, AngleUnit::kDms).intersects(deg_to_rad(Interval(12.5))));
  EXPECT_TRUE(angle_to_rad(-12.30, AngleUnit::kDms).intersects(deg_to_rad(Interval(-12.5))));
  // 59 min 59.9 s
  EXPECT_TRUE(angle_to_rad(7.59599, AngleUnit::kDms)
                  .intersects(deg_to_rad(Interval(7.0) + Interval(59.0) / Interval(60.0) +
                                         Interval(59.9) / Interval(3600.0))));
  EXPECT_THROW(angle_to_rad(12.60, AngleUnit::kDms), InvalidInput);    // 60 minutes
  EXPECT_THROW(angle_to_rad(12.5960, AngleUnit::kDms), InvalidInput);  // 60 seconds
}

// DDD.MMSS readings of every size up to the readings' limit: each valid one (minutes and seconds
// below 60, hundredths of a second) holds its exact angle or, from about 1.8e13 where the decimal
// cannot tell its minutes and seconds apart, is refused as such; none is refused as 60 minutes or
// seconds. Before, valid readings from about 1e11 were refused as 60 minutes or seconds (a 59' at
// 3.6e13 among them), and from about 4e13 the split itself dropped valid values of the enclosure
// (the rounding of the conversion to radians happened to cover them in these trials).
TEST(AngleConventions, DmsReadingsOfEverySizeHoldTheirAngleOrAreRefusedAsTooLarge) {
  std::mt19937_64 rng(57);
  const long double pi_l = 3.141592653589793238462643383279502884L;
  int accepted = 0, refused = 0;
  for (int trial = 0; trial < scaled(20000); ++trial) {
    const double exponent = std::uniform_real_distribution<double>(0.0, 15.0)(rng);
    const auto degrees = static_cast<long long>(std::pow(10.0, exponent));
    const int minutes = static_cast<int>(rng() % 60);
    const int centiseconds = trial % 7 == 0 ? 5999 : static_cast<int>(rng() % 6000);
    char text[64];
    std::snprintf(text, sizeof text, "%lld.%02d%04d", degrees, minutes, centiseconds);
    const double x = std::strtod(text, nullptr);
    if (std::fabs(x) > kMaxAngleReading) continue;
    const long double exact_deg =
        static_cast<long double>(degrees) + minutes / 60.0L + centiseconds / 360000.0L;
    const long double exact = exact_deg * pi_l / 180.0L;
    try {
      const Interval a = angle_to_rad(x, AngleUnit::kDms);
      const long double tol = std::fabs(exact) * 4.0L * std::numeric_limits<long double>::epsilon();
      EXPECT_LE(a.lo(), exact + tol) << text;
      EXPECT_GE(a.hi(), exact - tol) << text;
      ++accepted;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("cannot tell its minutes and seconds apart"),
                std::string::npos)
          << text << ": " << e.what();
      EXPECT_GT(degrees, 17'000'000'000'000LL) << text << ": " << e.what();
      ++refused;
    }
  }
  EXPECT_GT(accepted, scaled(20000) * 8 / 10);
  EXPECT_GT(refused, 0);
  // A hunt's two: 59.9999" whose enclosure reaches 60" is taken; a 59' at 3.6e13, whose reached
  // 60' and was refused as 60 minutes, is beyond the split.
  EXPECT_NO_THROW(angle_to_rad(360000000000.5959999, AngleUnit::kDms));
  EXPECT_NO_THROW(angle_to_rad(10000000000000.59, AngleUnit::kDms));
  try {
    angle_to_rad(36000000000000.59, AngleUnit::kDms);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("cannot tell its minutes"), std::string::npos) << e.what();
  }
}

TEST(AngleSigmas, BoundsAreBoundSigmasTimesTheDatasheetSigmaInEachUnit) {
  Scene s;
  s.angle_sigma = AngleSigma{1.0, 0.3, SigmaUnit::kArcsec};
  s.bound_sigmas = 3.0;
  AngleBounds b = angle_bounds(s);
  EXPECT_TRUE(b.azimuth.contains(-3.0 * 4.84813681109536e-6));
  EXPECT_TRUE(b.azimuth.contains(3.0 * 4.84813681109536e-6));
  EXPECT_LT(b.azimuth.hi(), 3.0 * 4.8481368110954e-6);
  EXPECT_LT(b.elevation.hi(), 0.9 * 4.8481368110954e-6);
  s.angle_sigma = AngleSigma{0.3, 0.3, SigmaUnit::kMgon};  // 0.3 mgon = 0.972 arcsec
  s.bound_sigmas = 2.0;
  b = angle_bounds(s);
  EXPECT_GE(b.azimuth.hi(), 0.6e-3 * 3.14159265358979 / 200.0);
  EXPECT_LT(b.azimuth.hi(), 0.6e-3 * 3.1415926535898 / 200.0);
  s.angle_sigma = AngleSigma{0.05, 0.05, SigmaUnit::kMrad};
  s.bound_sigmas = 3.0;
  b = angle_bounds(s);
  EXPECT_GE(b.azimuth.hi(), 1.5e-4);
  EXPECT_LT(b.azimuth.hi(), 1.5e-4 * (1 + 1e-14));
  // Without angle_sigma the arcsecond bounds are used, as before.
  s.angle_sigma.reset();
  s.azimuth_error_arcsec = 100.0;
  EXPECT_EQ(angle_bounds(s).azimuth, arcsec_to_rad(decimal_bound(100.0)));
}

// Angles as whole counts of 0.00225 degrees = 0.0025 gon = 0.04 mil = 8.1 arc
// seconds, written as exact decimals in each unit.
std::string fixed(long long n, int decimals) {
  const bool neg = n < 0;
  const long long a = neg ? -n : n;
  long long p = 1;
  for (int i = 0; i < decimals; ++i) p *= 10;
  std::string frac = std::to_string(a % p);
  frac = std::string(decimals - frac.size(), '0') + frac;
  return (neg ? "-" : "") + std::to_string(a / p) + "." + frac;
}
double written(long long counts, AngleUnit unit) {
  std::string text;
  switch (unit) {
    case AngleUnit::kDeg:
      text = fixed(counts * 225, 5);
      break;
    case AngleUnit::kGon:
      text = fixed(counts * 25, 4);
      break;
    case AngleUnit::kMil:
      text = fixed(counts * 4, 2);
      break;
    case AngleUnit::kDms: {
      const long long t = (counts < 0 ? -counts : counts) * 81;  // tenths of arc seconds
      const long long d = t / 36000, m = (t % 36000) / 600, s10 = t % 600;
      text = fixed((counts < 0 ? -1 : 1) * (d * 100000 + m * 1000 + s10), 5);
      break;
    }
    case AngleUnit::kRad:
      return static_cast<double>(counts) * 0.00225L * 3.14159265358979323846264L / 180.0L;
  }
  return std::strtod(text.c_str(), nullptr);
}
long long turn_counts(AngleUnit) { return 160000; }  // 360 / 0.00225

// Whether [b] holds the exact direction of the counts widened by the exact 100".
bool holds_reading(const DirectionBox& b, const std::array<long long, 2>& counts) {
  constexpr long double kPi = 3.14159265358979323846264338327950288L;
  const long double q = 0.00225L * kPi / 180.0L, bound = 100.0L * kPi / 648000.0L;
  const long double az = counts[0] * q, el = counts[1] * q;
  const long double tol = 1e-17L;
  const bool el_ok = b.elevation.lo() <= el - bound + tol && b.elevation.hi() >= el + bound - tol;
  for (int m = -3; m <= 3; ++m) {
    const long double a = az + m * 2.0L * kPi;
    if (b.azimuth.lo() <= a - bound + tol && b.azimuth.hi() >= a + bound - tol) return el_ok;
  }
  return false;
}

struct Rewritten {
  Scene scene;
  bool exact;  // the same real angles in the same arithmetic: bit for bit
};

Rewritten rewrite(const Scene& base,
                  const std::vector<std::array<std::array<long long, 2>, 3>>& counts,
                  const AngleConventions& c, long long zero_counts, bool face_two) {
  Rewritten out{base, false};
  out.scene.angles = c;
  out.scene.angles.hz_zero = zero_counts == 0 ? 0.0 : written(zero_counts, c.unit);
  const long long quarter = turn_counts(c.unit) / 4;
  for (std::size_t i = 0; i < base.stops.size(); ++i) {
    for (int m = 0; m < 3; ++m) {
      const long long az = counts[i][m][0], el = counts[i][m][1];
      long long hz = c.horizontal == HorizontalSense::kCcw ? zero_counts + az : zero_counts - az;
      long long v = c.vertical == VerticalAngle::kZenith ? quarter - el : el;
      if (face_two) {
        hz += 2 * quarter;
        v = c.vertical == VerticalAngle::kZenith ? 4 * quarter - v
                                                 : (v >= 0 ? 2 : -2) * quarter - v;
      }
      out.scene.stops[i].measurements[m] =
          measured_direction({written(hz, c.unit), written(v, c.unit)}, out.scene.angles);
    }
  }
  out.exact = c.unit == AngleUnit::kDeg && c.vertical == VerticalAngle::kElevation &&
              zero_counts == 0 && !face_two;
  return out;
}

TEST(AngleConventions, TheSameSceneInEveryConventionGivesTheSameCandidates) {
  std::mt19937_64 rng(1616);
  SimulationOptions o;
  o.stops = 2;
  o.azimuth_error_arcsec = o.elevation_error_arcsec = 90.0;  // + 4.05" of rounding < 100"
  LocateOptions lo;
  lo.all_stops = true;
  lo.threads = 1;
  int exact = 0, containing = 0;
  const int scenes = testing::scaled(12);
  for (int trial = 0; trial < scenes; ++trial) {
    SimulatedScene sim = simulate_scene(o, &rng);
    Scene base = sim.scene;
    base.azimuth_error_arcsec = base.elevation_error_arcsec = 100.0;
    std::vector<std::array<std::array<long long, 2>, 3>> counts(base.stops.size());
    for (std::size_t i = 0; i < base.stops.size(); ++i) {
      for (int m = 0; m < 3; ++m) {
        Direction& d = base.stops[i].measurements[m];
        counts[i][m] = {std::llround(d.azimuth_deg / 0.00225),
                        std::llround(d.elevation_deg / 0.00225)};
        d.azimuth_deg = written(counts[i][m][0], AngleUnit::kDeg);
        d.elevation_deg = written(counts[i][m][1], AngleUnit::kDeg);
      }
    }
    const LocateResult want = locate(base, lo);
    ASSERT_EQ(want.stops.size(), base.stops.size());
    const AngleBounds bounds = angle_bounds(base);
    for (AngleUnit u :
         {AngleUnit::kDeg, AngleUnit::kGon, AngleUnit::kMil, AngleUnit::kDms, AngleUnit::kRad}) {
      for (HorizontalSense h : {HorizontalSense::kCcw, HorizontalSense::kCw}) {
        for (VerticalAngle va : {VerticalAngle::kElevation, VerticalAngle::kZenith}) {
          for (long long zero : {0LL, 12345LL}) {
            for (bool face_two : {false, true}) {
              if (u == AngleUnit::kRad && zero != 0) continue;
              const Rewritten rw = rewrite(base, counts, {u, h, va, 0.0}, zero, face_two);
              ASSERT_NO_THROW(validate(rw.scene));
              const LocateResult got = locate(rw.scene, lo);
              ASSERT_EQ(got.stops.size(), want.stops.size());
              for (std::size_t i = 0; i < want.stops.size(); ++i) {
                // every direction the base scene allows, the rewritten one allows
                for (int m = 0; m < 3; ++m) {
                  const DirectionBox a = direction_box(base.stops[i].measurements[m], {}, bounds);
                  const DirectionBox b =
                      direction_box(rw.scene.stops[i].measurements[m], rw.scene.angles, bounds);
                  if (u != AngleUnit::kRad) {
                    EXPECT_TRUE(holds_reading(b, counts[i][m])) << to_string(u);
                  }
                  if (rw.exact) {
                    EXPECT_EQ(a.elevation, b.elevation);
                    EXPECT_TRUE(a.azimuth == b.azimuth || a.azimuth == -(-b.azimuth));
                  }
                }
                const auto& wc = want.stops[i].candidates;
                const auto& gc = got.stops[i].candidates;
                ASSERT_EQ(gc.size(), wc.size()) << to_string(u) << " stop " << i;
                for (std::size_t k = 0; k < wc.size(); ++k) {
                  EXPECT_EQ(gc[k].association, wc[k].association);
                  for (int j = 0; j < 3; ++j) {
                    if (rw.exact) {
                      EXPECT_EQ(gc[k].r_hull[j], wc[k].r_hull[j]);
                    } else {
                      EXPECT_LE(gc[k].r_hull[j].lo(), wc[k].r_hull[j].lo() + 1e-9);
                      EXPECT_GE(gc[k].r_hull[j].hi(), wc[k].r_hull[j].hi() - 1e-9);
                    }
                  }
                }
                EXPECT_TRUE(testing::covered(got.stops[i], sim.association[i], sim.r[i]));
              }
              (rw.exact ? exact : containing)++;
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(exact, 2 * scenes);  // deg, ccw and cw, elevation, hz_zero 0, face I
  EXPECT_GT(containing, 50 * scenes);
}

}  // namespace
}  // namespace setloc
