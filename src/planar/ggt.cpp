// Fast improved GGT: Esteves, Carvalho & Couto 2006, Fig. 2, with every angle but the inputs kept
// as a (cos, sin) pair. u = b1 - b2 is the ray of step 8 (angle phi, length L12), w = b3 - b1; then
// L12 L31 (cos sigma, sin sigma) = (u.w, w x u) and the sines and cosines of gamma = sigma -
// lambda31 follow by the difference formulas.
#include "setloc/planar/ggt.hpp"

#include <cmath>

#include "fast_trig.hpp"
#include "scene.hpp"

namespace setloc::planar {

SETLOC_PLANAR_CLONES
Fix ggt(const Beacons& b, const Bearings& z, const FixOptions& options) {
  const double scale2 = detail::checked_scale_squared(b, z, options);
  if (scale2 == 0.0) return detail::no_fix(FixStatus::kInvalid);

  // Steps 2-5: lambda12 and lambda31 enter only through sin and cos; which half
  // turn they lie in (the tests of steps 12-14) is the sign of the sine.
  const double l12 = z[1] - z[0];
  const double l31 = z[0] - z[2];
  detail::SinCos sc12, sc31;
  detail::fast_sincos2(l12, l31, &sc12, &sc31);
  const double s12 = sc12.s, c12 = sc12.c;
  const double s31 = sc31.s, c31 = sc31.c;

  // Steps 6-9.
  const double ux = b[0].x - b[1].x;
  const double uy = b[0].y - b[1].y;
  const double wx = b[2].x - b[0].x;
  const double wy = b[2].y - b[0].y;
  const double l12sq = ux * ux + uy * uy;
  const double m = ux * wx + uy * wy;  // L12 L31 cos(sigma)
  const double k = wx * uy - wy * ux;  // L12 L31 sin(sigma)

  // Steps 10-11, numerator and denominator times L12:
  // L12 L31 sin(gamma) = k c31 - m s31, L12 L31 cos(gamma) = m c31 + k s31;
  // num = sin(lambda12) kk with kk = L12 (L12 sin(lambda31) - L31 sin(gamma)).
  const double kk = l12sq * s31 - (k * c31 - m * s31);
  double sn = s12 * kk;
  double cn = s12 * (m * c31 + k * s31) - l12sq * c12 * s31;
  // |W|^2 = num^2 + den^2 = (sn^2 + cn^2) / L12^2 (FixOptions).
  const double w2 = sn * sn + cn * cn;
  const double tol = options.singular_tolerance;
  if (!(w2 > tol * tol * scale2 * l12sq)) return detail::no_fix(FixStatus::kSingular);

  if (sn != 0.0) {
    // Steps 11-13 in one: atan gives tau with cos(tau) >= 0, then tau moves by
    // 180 so that sin(tau) has the sign of sin(lambda12) (tau in [0, 180) for
    // lambda12 < 180, in (-180, 0] above). sin(tau) ~ sn = sin(lambda12) kk,
    // so that is (cn, sn) times the sign of kk.
    const double f = std::copysign(1.0, kk);
    cn *= f;
    sn *= f;
  } else {
    // tau = 0 or 180: the robot on the line through beacons 1 and 2
    // (lambda12 = 0 or 180). Step 11 gives tau = 0 (cn > 0: w2 > 0), steps
    // 12-13 leave it, and step 14 makes it 180 when the robot is beyond beacon 1.
    cn = std::fabs(cn);
    const bool sigma_positive = k > 0.0 || (k == 0.0 && m < 0.0);
    const bool sigma_negative = k < 0.0;
    const bool l31_above_180 = s31 < 0.0;
    const bool l31_below_180 = s31 > 0.0 || (s31 == 0.0 && c31 > 0.0);
    if ((sigma_positive && l31_above_180) || (sigma_negative && l31_below_180)) cn = -cn;
  }

  // g = L12 |(cn, sn)| (cos, sin)(phi + tau): the direction robot -> beacon 1.
  const double gx = cn * ux - sn * uy;
  const double gy = cn * uy + sn * ux;
  // Steps 15-16 as L1 = (u x R(lambda12) g^) / sin(lambda12), or
  // (w x R(-lambda31) g^) / sin(lambda31); the cross product with g itself
  // carries |g|, so L1 g^ = cross g / (sin |g|^2) with |g|^2 = L12^2 w2. Both
  // are computed and one is picked by index: the test is as good as random.
  const double r12x = c12 * gx - s12 * gy;
  const double r12y = s12 * gx + c12 * gy;
  const double r31x = c31 * gx + s31 * gy;
  const double r31y = c31 * gy - s31 * gx;
  const double crosses[2] = {wx * r31y - wy * r31x, ux * r12y - uy * r12x};
  const double sines[2] = {s31, s12};
  const int step15 = static_cast<int>(std::fabs(s12) > std::fabs(s31));
  const double cross = crosses[step15];
  const double sine = sines[step15];
  // One division serves steps 17-18 and the reliability:
  // 1/|D| = |sin l12 sin l23 sin l31| / |W|^2 = |s12 s23 s31| L12^2 / w2,
  // with sin l23 = -sin(l12 + l31).
  const double inv = 1.0 / (sine * l12sq * w2);
  const double scale = cross * inv;
  // Steps 17-19: (x, y) = b1 - L1 g^.
  const double x = b[0].x - scale * gx;
  const double y = b[0].y - scale * gy;
  const double theta = detail::fast_atan2(gy, gx) - z[0];
  const double s23 = -(s12 * c31 + c12 * s31);
  const double reliability = std::fabs(s12 * s23 * s31 * sine * inv) * (l12sq * l12sq);
  return detail::finish(b, scale2, options, x, y, theta, reliability);
}

namespace {

#if defined(__GNUC__)
using detail::Double4;
using detail::Int4;

// ggt() above in four lanes, operation for operation, so that every lane kept
// (ok) holds the bits ggt() computes; the lanes where ggt() would leave its
// fast path (an angle beyond fast_sincos's range, the singular test, the
// step-14 branch sn = 0, libm's atan2) are cleared for the scalar solver.
SETLOC_HOT_INLINE detail::FixLanes ggt_lanes(const Beacons& b, double scale2,
                                             const FixOptions& options, Double4 z0, Double4 z1,
                                             Double4 z2) {
  using detail::abs_lanes;
  using detail::select;
  detail::FixLanes f;
  const Double4 l12 = z1 - z0;
  const Double4 l31 = z0 - z2;
  f.ok = (abs_lanes<Double4, Int4>(l12) <= detail::kReduceLimit) &
         (abs_lanes<Double4, Int4>(l31) <= detail::kReduceLimit);
  const detail::SinCosOf<Double4> sc12 = detail::sincos_lanes<Double4, Int4>(l12);
  const detail::SinCosOf<Double4> sc31 = detail::sincos_lanes<Double4, Int4>(l31);
  const Double4 s12 = sc12.s, c12 = sc12.c;
  const Double4 s31 = sc31.s, c31 = sc31.c;
  const double ux = b[0].x - b[1].x;
  const double uy = b[0].y - b[1].y;
  const double wx = b[2].x - b[0].x;
  const double wy = b[2].y - b[0].y;
  const double l12sq = ux * ux + uy * uy;
  const double m = ux * wx + uy * wy;
  const double k = wx * uy - wy * ux;
  const Double4 kk = l12sq * s31 - (k * c31 - m * s31);
  const Double4 sn0 = s12 * kk;
  const Double4 cn0 = s12 * (m * c31 + k * s31) - l12sq * c12 * s31;
  const Double4 w2 = sn0 * sn0 + cn0 * cn0;
  const double tol = options.singular_tolerance;
  f.ok &= (w2 > tol * tol * scale2 * l12sq) & (sn0 != 0.0);
  // cn, sn times copysign(1, kk): their signs flipped where kk is negative.
  const Int4 flip = std::bit_cast<Int4>(kk) & detail::sign_mask<Int4>();
  const Double4 cn = std::bit_cast<Double4>(std::bit_cast<Int4>(cn0) ^ flip);
  const Double4 sn = std::bit_cast<Double4>(std::bit_cast<Int4>(sn0) ^ flip);
  const Double4 gx = cn * ux - sn * uy;
  const Double4 gy = cn * uy + sn * ux;
  const Double4 r12x = c12 * gx - s12 * gy;
  const Double4 r12y = s12 * gx + c12 * gy;
  const Double4 r31x = c31 * gx + s31 * gy;
  const Double4 r31y = c31 * gy - s31 * gx;
  const Int4 step15 = abs_lanes<Double4, Int4>(s12) > abs_lanes<Double4, Int4>(s31);
  const Double4 cross = select(step15, ux * r12y - uy * r12x, wx * r31y - wy * r31x);
  const Double4 sine = select(step15, s12, s31);
  const Double4 inv = 1.0 / (sine * l12sq * w2);
  const Double4 scale = cross * inv;
  f.x = b[0].x - scale * gx;
  f.y = b[0].y - scale * gy;
  f.theta = detail::atan2_lanes<Double4, Int4>(gy, gx, &f.ok) - z0;
  const Double4 s23 = -(s12 * c31 + c12 * s31);
  f.reliability = abs_lanes<Double4, Int4>(s12 * s23 * s31 * sine * inv) * (l12sq * l12sq);
  return f;
}
#endif

}  // namespace

SETLOC_PLANAR_CLONES
void ggt_batch(const Beacons& b, std::span<const Bearings> z, std::span<Fix> fixes,
               const FixOptions& options) {
#if defined(__GNUC__)
  detail::solve_in_lanes(b, z, fixes, options, &ggt, &ggt_lanes);
#else
  detail::solve_in_lanes(b, z, fixes, options, &ggt, nullptr);
#endif
}

}  // namespace setloc::planar
