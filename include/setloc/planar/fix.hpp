// Planar three-beacon fix: the types the planar solvers share.
// Bearings lambda_i are angles of beacon i measured counterclockwise from the
// robot heading (radians, any real value); theta is the heading in the world
// frame, in (-pi, pi]: lambda_i = atan2(y_i - y, x_i - x) - theta (mod 2 pi).
#pragma once

#include <array>
#include <cmath>
#include <numbers>
#include <utility>

namespace setloc::planar {

struct Point2 {
  double x = 0.0;
  double y = 0.0;
};

using Beacons = std::array<Point2, 3>;
using Bearings = std::array<double, 3>;  // radians, counterclockwise from heading

enum class FixStatus {
  kOk,
  // No unique fix: robot on the circle through three non-collinear beacons,
  // on the line of three collinear beacons, or on a beacon.
  kSingular,
  // Not a number among the inputs, or coincident beacons.
  kInvalid,
};

const char* to_string(FixStatus s);  // "ok", "singular", "invalid"

// Which planar solver: the improved GGT (ggt.hpp) or ToTal (total.hpp).
enum class Method { kGgt, kTotal };

// The names the command (--method) and the Python module give them.
inline constexpr std::pair<const char*, Method> kMethodNames[] = {{"ggt", Method::kGgt},
                                                                  {"total", Method::kTotal}};

// "ggt" or "total".
constexpr const char* to_string(Method m) {
  for (const auto& [name, method] : kMethodNames)
    if (method == m) return name;
  return "unknown";
}

struct Fix {
  FixStatus status = FixStatus::kInvalid;
  double x = 0.0;  // world frame
  double y = 0.0;
  double theta = 0.0;  // heading, radians in (-pi, pi]
  // ToTal's reliability measure 1/|D| (Pierlot & Van Droogenbroeck 2014), in
  // 1/length^2: it grows without bound towards the singular circle, where the
  // fix is untrustworthy, and is 0 on a line through two beacons (D infinite).
  // x, y, theta and reliability are 0 unless status is kOk.
  double reliability = 0.0;
};

// Tolerances of the planar solvers, relative to the scene scale S = the largest
// distance between two beacons, so that they do not change with the units.
// With W = sin(l23) (b1 - b2) + sin(l12) R(l31) (b3 - b2) (l_ij = lambda_j -
// lambda_i, R a rotation; docs/planar.md), ToTal's D = |W|^2 / (sin l12 sin l23
// sin l31) and |W| is GGT's sqrt(num^2 + den^2) of step 11; W = 0 exactly on
// the singular circle and line, and a bearing error e moves the fix by about
// e S^2 / |W|.
struct FixOptions {
  double coincident_tolerance = 1e-12;  // beacons closer than this * S: kInvalid
  double singular_tolerance = 1e-10;    // |W| <= this * S: kSingular
  double beacon_tolerance = 1e-10;      // fix closer than this * S to a beacon: kSingular
};

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

constexpr double deg_to_rad(double degrees) { return degrees * kRadPerDeg; }
constexpr double rad_to_deg(double radians) { return radians / kRadPerDeg; }

// The angle brought into (-pi, pi] by whole turns of the double 2 pi; exact
// (Sterbenz) for |a| <= 3 pi, the usual case, and by std::remainder beyond.
inline double wrap_angle(double a) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (std::fabs(a) < 3.0 * kPi) {  // one turn at most: two compare-and-adjust steps
    a = a > kPi ? a - kTwoPi : a;
    return a <= -kPi ? a + kTwoPi : a;
  }
  a = std::remainder(a, kTwoPi);  // NaN stays NaN
  return a <= -kPi ? a + kTwoPi : a;
}

}  // namespace setloc::planar
