// Improved GGT, Esteves, Carvalho & Couto 2006, Fig. 2 line by line in degrees, with the operators
// restored by papers/README.md. The only additions are the input checks, the
// singular test on step 11 (num = den = 0 is the circle) and a loop in steps
// 20-21: phi + tau - lambda1 reaches (-720, 360], one correction is not enough.
#include <cmath>
#include <numbers>

#include "scene.hpp"
#include "setloc/planar/ggt.hpp"

namespace setloc::planar {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// A bearing in radians as degrees in [0, 360), the range Fig. 2 assumes.
double degrees_0_360(double radians) {
  double d = std::remainder(radians, 2.0 * std::numbers::pi) * kDegPerRad;
  if (d < 0.0) d += 360.0;
  return d >= 360.0 ? 0.0 : d;
}

// sin and cos of an angle in degrees, reduced exactly to [-45, 45] first so
// that multiples of 90 give exact zeros and the signs always match the
// quadrant: the half-turn tests of steps 12-14 and the sign of sin(lambda12)
// must agree, also at lambda12 = 180 + 1 ulp.
struct SinCos {
  double s;
  double c;
};

SinCos sincos_deg(double degrees) {
  double r = std::fmod(degrees, 360.0);  // exact
  if (r < 0.0) r += 360.0;
  if (r >= 360.0) r = 0.0;
  int quadrant = static_cast<int>(r / 90.0);
  if (quadrant > 3) quadrant = 3;
  double t = r - 90.0 * quadrant;  // exact (Sterbenz), in [0, 90)
  bool complement = t > 45.0;
  if (complement) t = 90.0 - t;  // exact
  const double rad = t / kDegPerRad;
  double s = std::sin(rad);
  double c = std::cos(rad);
  if (complement) {
    const double tmp = s;
    s = c;
    c = tmp;
  }
  switch (quadrant) {
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    case 3:
      return {-c, s};
    default:
      return {s, c};
  }
}

double sin_deg(double d) { return sincos_deg(d).s; }
double cos_deg(double d) { return sincos_deg(d).c; }
double atan_deg(double t) { return std::atan(t) * kDegPerRad; }

// In (-180, 180], as steps 8 and 9 ask.
double atan2_deg(double y, double x) {
  const double a = std::atan2(y, x) * kDegPerRad;
  return a <= -180.0 ? a + 360.0 : a;
}

double wrap_180(double d) {
  while (d <= -180.0) d += 360.0;
  while (d > 180.0) d -= 360.0;
  return d;
}

}  // namespace

Fix ggt_reference(const Beacons& b, const Bearings& z, const FixOptions& options) {
  const double scale2 = detail::checked_scale_squared(b, z, options);
  // Step 1: three beacons or nothing.
  if (scale2 == 0.0) return detail::no_fix(FixStatus::kInvalid);
  const double x1 = b[0].x, y1 = b[0].y;
  const double x2 = b[1].x, y2 = b[1].y;
  const double x3 = b[2].x, y3 = b[2].y;
  const double lambda1 = degrees_0_360(z[0]);
  const double lambda2 = degrees_0_360(z[1]);
  const double lambda3 = degrees_0_360(z[2]);

  // Steps 2-5.
  double lambda12 = lambda2 - lambda1;
  if (lambda1 > lambda2) lambda12 = 360.0 + (lambda2 - lambda1);
  double lambda31 = lambda1 - lambda3;
  if (lambda3 > lambda1) lambda31 = 360.0 + (lambda1 - lambda3);

  // Steps 6-7.
  const double L12 = std::hypot(x1 - x2, y1 - y2);
  const double L31 = std::hypot(x3 - x1, y3 - y1);

  // Steps 8-10.
  const double phi = atan2_deg(y1 - y2, x1 - x2);
  const double sigma = wrap_180(phi - atan2_deg(y3 - y1, x3 - x1));
  const double gamma = sigma - lambda31;

  // Step 11.
  const double num = sin_deg(lambda12) * (L12 * sin_deg(lambda31) - L31 * sin_deg(gamma));
  const double den =
      L31 * sin_deg(lambda12) * cos_deg(gamma) - L12 * cos_deg(lambda12) * sin_deg(lambda31);
  // num = den = 0 leaves tau free: the robot is on the circle (or the line).
  const double tol = options.singular_tolerance;
  const double w2 = num * num + den * den;
  if (!(w2 > tol * tol * scale2)) return detail::no_fix(FixStatus::kSingular);
  double tau = atan_deg(num / den);  // den = 0: num / den = +-inf, tau = +-90

  // Steps 12-14.
  if (lambda12 < 180.0 && tau < 0.0) tau = tau + 180.0;
  if (lambda12 > 180.0 && tau > 0.0) tau = tau - 180.0;
  if (tau == 0.0 && ((sigma > 0.0 && lambda31 > 180.0) || (sigma < 0.0 && lambda31 < 180.0))) {
    tau = 180.0;
  }

  // Steps 15-16.
  double L1;
  if (std::fabs(sin_deg(lambda12)) > std::fabs(sin_deg(lambda31))) {
    L1 = L12 * sin_deg(tau + lambda12) / sin_deg(lambda12);
  } else {
    L1 = L31 * sin_deg(tau + sigma - lambda31) / sin_deg(lambda31);
  }

  // Steps 17-21.
  const double xR = x1 - L1 * cos_deg(phi + tau);
  const double yR = y1 - L1 * sin_deg(phi + tau);
  const double thetaR = wrap_180(phi + tau - lambda1);

  // 1/|D| in ToTal's sense (FixOptions): |sin l12 sin l23 sin l31| / |W|^2.
  const double reliability =
      std::fabs(sin_deg(lambda12) * sin_deg(lambda3 - lambda2) * sin_deg(lambda31)) / w2;
  return detail::finish(b, scale2, options, xR, yR, thetaR / kDegPerRad, reliability);
}

}  // namespace setloc::planar
