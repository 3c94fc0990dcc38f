// Geometric dilution of precision (Kelly 2004): for z = h(x) with a square
// Jacobian H = dh/dx, GDOP = |det H^-1| (eq. 12) and, for C_z = sigma^2 I,
// C_x = sigma^2 H^-1 H^-T (eq. 10). Closed forms, theta the angle between the
// lines of sight and r_i the ranges: two ranges 1 / |sin theta| (Fig. 4); two
// bearings, known heading, r1 r2 / |sin theta| (Fig. 5); three bearings, unknown
// heading (x, y, theta): r1 r2 r3 / |r3 sin t12 + r1 sin t23 + r2 sin t31|, t_ij
// the oriented angle from line of sight i to j (0 on the circle through the beacons).
#pragma once

#include <array>

#include <Eigen/Core>

#include "setloc/eigen.hpp"
#include "setloc/planar/fix.hpp"

namespace setloc::gdop {

using planar::Point2;

enum class Model {
  kRange,          // z = (r1, r2), r_i = |b_i - p|; state (x, y)
  kBearing,        // z = (atan2 of b_i - p) - known heading, i = 1, 2; state (x, y)
  kTriangulation,  // three bearings, heading unknown; state (x, y, theta)
};

const char* to_string(Model m);  // "range", "bearing", "triangulation"

// Beacons a model uses: the first two, or all three for kTriangulation.
constexpr int beacons_used(Model m) { return m == Model::kTriangulation ? 3 : 2; }

// The closed forms of the header comment, from the angles of the lines of
// sight. Singular on the line through the beacons (range, bearing), on the
// circle through three non-collinear or the line of three collinear beacons
// (triangulation), and on a beacon: +infinity where the denominator is exactly
// 0 or a range is 0; rounding leaves large finite values on the curves.
double range_gdop(const Point2& b1, const Point2& b2, const Point2& p);
double bearing_gdop(const Point2& b1, const Point2& b2, const Point2& p);
double triangulation_gdop(const planar::Beacons& b, const Point2& p);

// The analytic Jacobians H = dz/dx. Range rows (p - b_i)^T / r_i; bearing rows
// ((y_i - y), -(x_i - x)) / r_i^2; triangulation is planar::bearing_jacobian.
// Not finite on a beacon.
Eigen::Matrix2d range_jacobian(const Point2& b1, const Point2& b2, const Point2& p);
Eigen::Matrix2d bearing_jacobian(const Point2& b1, const Point2& b2, const Point2& p);

// The Jacobian of `model` at p (2 x 2 models in the top-left block, the rest
// zero) by central differences of h with step `step` (in length units; theta
// is stepped by step / S, S the largest beacon distance).
Eigen::Matrix3d finite_difference_jacobian(Model model, const planar::Beacons& b, const Point2& p,
                                           double step);

// |det H|^-1 by LU with partial pivoting; +infinity when H is singular or not finite.
double determinant_gdop(const Eigen::Matrix2d& h);
double determinant_gdop(const Eigen::Matrix3d& h);

// Kelly's GDOP of `model` at p: the closed form (it and determinant_gdop of
// the analytic Jacobian agreed to 5e-14 relative on 10^4 random scenes each,
// away from the singular set: tests/gdop).
double model_gdop(Model model, const planar::Beacons& b, const Point2& p);

// Standard deviations from C_x = sigma^2 H^-1 H^-T: position sqrt(C_xx + C_yy)
// (the distance RMS, in length units) and heading sqrt(C_tt) (radians, 0 for
// the two-measurement models). sigma in metres for kRange, radians otherwise.
// +infinity where H is singular; both 0 for sigma = 0.
struct Precision {
  double position = 0.0;
  double heading = 0.0;
};
Precision model_precision(Model model, const planar::Beacons& b, const Point2& p, double sigma);

}  // namespace setloc::gdop
