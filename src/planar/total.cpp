// ToTal (Pierlot & Van Droogenbroeck 2014), the algorithm of its final summary,
// with beacon 2 as the origin of the modified coordinates.
#include "setloc/planar/total.hpp"

#include <cmath>

#include "fast_trig.hpp"
#include "scene.hpp"

namespace setloc::planar {

SETLOC_PLANAR_CLONES
Fix total(const Beacons& b, const Bearings& z, const FixOptions& options) {
  const double scale2 = detail::checked_scale_squared(b, z, options);
  if (scale2 == 0.0) return detail::no_fix(FixStatus::kInvalid);

  // 1. Modified beacon coordinates.
  const double x1 = b[0].x - b[1].x;
  const double y1 = b[0].y - b[1].y;
  const double x3 = b[2].x - b[1].x;
  const double y3 = b[2].y - b[1].y;

  // 2. The three cotangents T12 = cot(l2 - l1), T23 = cot(l3 - l2),
  // T31 = cot(l1 - l3), side by side (one vector division). The paper derives
  // T31 = (1 - T12 T23) / (T12 + T23) from the other two, the same value
  // since the three differences sum to a whole turn, but one division later.
  double t12, t23, t31;
  detail::fast_cot3(z[1] - z[0], z[2] - z[1], z[0] - z[2], kCotMax, &t12, &t23, &t31);

  // 3. Modified circle centres.
  const double x12 = x1 + t12 * y1;
  const double y12 = y1 - t12 * x1;
  const double x23 = x3 - t23 * y3;
  const double y23 = y3 + t23 * x3;
  const double x31 = (x3 + x1) + t31 * (y3 - y1);
  const double y31 = (y3 + y1) - t31 * (x3 - x1);

  // 4. k31'.
  const double dot = x1 * x3 + y1 * y3, cross = x1 * y3 - x3 * y1;
  const double k31 = dot + t31 * cross;

  // 5. D, twice the signed area of the triangle of centres:
  // (x12' - x23')(y23' - y31') - (y12' - y23')(x23' - x31') pivots on c23',
  // which enters both products; when T23 is large (robot near the line 2-3)
  // its T23^2 terms cancel and take every digit with them. The same area with
  // the pivot on the centre of smallest |T| has one large factor per product.
  // (Expanding D into a sum of T p, T q terms would avoid that too, but then
  // near the circle D ~ d^2 comes out of terms ~ T S^2: error ~ (S/d)^2 eps.)
  // With the centres in the cyclic order c12', c23', c31' (c23' the paper's
  // pivot), the pivot p gives D = (c[p-1] - c[p]) x (c[p] - c[p+1]); p is an
  // index, not a branch, since which |T| is smallest is as good as random.
  const double m12 = std::fabs(t12), m23 = std::fabs(t23), m31 = std::fabs(t31);
  const int p23 = static_cast<int>(m23 <= m12) & static_cast<int>(m23 <= m31);
  const int p12 = static_cast<int>(m12 <= m31);
  const int p = p23 + 2 * ((1 - p23) & (1 - p12));  // 1, else 0, else 2
  const double cx[5] = {x12, x23, x31, x12, x23};
  const double cy[5] = {y12, y23, y31, y12, y23};
  const double d_near =
      (cx[p + 2] - cx[p]) * (cy[p] - cy[p + 1]) - (cy[p + 2] - cy[p]) * (cx[p] - cx[p + 1]);
  // Far away (every |T| >= kFarCot: the three bearings within 14 deg of one line) even the
  // smallest |T| is large, and the pivot form cancels T^2 S^2 terms that hold the rounding of
  // the three bearing differences, whose cotangents then miss T12 T23 + T23 T31 + T31 T12 = 1 by
  // ~eps T^3: at r = 3e5 S the fix came out 1e-4 r off. The expanded form has that identity
  // built in and errs by ~eps T^2 S^2 there; it is taken where its terms cancel by less than
  // a factor min |T| (their absolute sum <= min |T| |D|). Near the circle (D ~ d^2) they cancel
  // by far more, and the pivot form is the better one (docs/planar.md).
  const double n1 = x1 * x1 + y1 * y1, n3 = x3 * x3 + y3 * y3;
  const double d_far = -(t12 + t31) * n1 - (t23 + t31) * n3 + 2.0 * t31 * dot - 2.0 * cross;
  const double terms = std::fabs(t12 + t31) * n1 + std::fabs(t23 + t31) * n3 +
                       2.0 * std::fabs(t31 * dot) + 2.0 * std::fabs(cross);
  const double m_min = std::fmin(m12, std::fmin(m23, m31));
  const bool far = (m_min >= kFarCot) & (m_min * std::fabs(d_far) >= terms);
  const double d = far ? d_far : d_near;
  // D = |W|^2 / (sin l12 sin l23 sin l31), 1 / sin^2 = 1 + T^2 (FixOptions):
  // |W| <= tol S  <=>  D^2 <= tol^4 S^4 (1 + T12^2)(1 + T23^2)(1 + T31^2).
  const double tol2 = options.singular_tolerance * options.singular_tolerance * scale2;
  const double cosecants2 = (1.0 + t12 * t12) * (1.0 + t23 * t23) * (1.0 + t31 * t31);
  // Every |T| beyond kSingularCot: the robot sees the beacons within 1e-12 rad of one line, so
  // r >~ 1e12 S and |W| ~ S^2 / r is below the tolerance (or every bearing difference is 0 or
  // pi, and no fix exists), whatever the cancelling D says.
  const bool beyond = (m12 >= kSingularCot) & (m23 >= kSingularCot) & (m31 >= kSingularCot);
  if (!(d * d > tol2 * tol2 * cosecants2) || beyond) return detail::no_fix(FixStatus::kSingular);

  // 6. Robot position R = B2 + (k31' / D) v, v = (y12' - y23', x23' - x12')
  // (perpendicular to the line of centres c12' c23', the radical axis of
  // circles 12 and 23, which passes through B2 and R). The heading comes from
  // the direction of B2 - R = -(k31' / D) v, so atan2 needs only v and the
  // sign of k31' / D and runs beside the division (the paper takes it from
  // beacon 1 after the position; the same angle).
  const double vx = y12 - y23;
  const double vy = x23 - x12;
  const double inv_d = 1.0 / d;
  const double x = b[1].x + (k31 * vx) / d;
  const double y = b[1].y + (k31 * vy) / d;
  const double towards_b2 = std::signbit(k31) != std::signbit(d) ? 1.0 : -1.0;
  const double theta = detail::fast_atan2(towards_b2 * vy, towards_b2 * vx) - z[1];
  return detail::finish(b, scale2, options, x, y, theta, std::fabs(inv_d));
}

namespace {

#if defined(__GNUC__)
using detail::Double4;
using detail::Int4;

// total() above in four lanes, operation for operation, so that every lane
// kept (ok) holds the bits total() computes; the branches of total() become
// lane masks, and the lanes where total() would leave its fast path (an
// angle beyond fast_cot's range, the singular test, libm's atan2) are
// cleared for the scalar solver.
SETLOC_HOT_INLINE detail::FixLanes total_lanes(const Beacons& b, double scale2,
                                               const FixOptions& options, Double4 z0, Double4 z1,
                                               Double4 z2) {
  using detail::abs_lanes;
  using detail::select;
  detail::FixLanes f;
  const Double4 a12 = z1 - z0, a23 = z2 - z1, a31 = z0 - z2;
  f.ok = (abs_lanes<Double4, Int4>(a12) <= detail::kReduceLimit) &
         (abs_lanes<Double4, Int4>(a23) <= detail::kReduceLimit) &
         (abs_lanes<Double4, Int4>(a31) <= detail::kReduceLimit);
  const double x1 = b[0].x - b[1].x;
  const double y1 = b[0].y - b[1].y;
  const double x3 = b[2].x - b[1].x;
  const double y3 = b[2].y - b[1].y;
  const Double4 t12 = detail::cot_lanes<Double4, Int4>(a12, kCotMax);
  const Double4 t23 = detail::cot_lanes<Double4, Int4>(a23, kCotMax);
  const Double4 t31 = detail::cot_lanes<Double4, Int4>(a31, kCotMax);
  const Double4 x12 = x1 + t12 * y1;
  const Double4 y12 = y1 - t12 * x1;
  const Double4 x23 = x3 - t23 * y3;
  const Double4 y23 = y3 + t23 * x3;
  const Double4 x31 = (x3 + x1) + t31 * (y3 - y1);
  const Double4 y31 = (y3 + y1) - t31 * (x3 - x1);
  const double dot = x1 * x3 + y1 * y3, cross = x1 * y3 - x3 * y1;
  const Double4 k31 = dot + t31 * cross;
  // The pivot p by masks: the centres c[p], c[p+1], c[p+2] of total().
  const Double4 m12 = abs_lanes<Double4, Int4>(t12), m23 = abs_lanes<Double4, Int4>(t23),
                m31 = abs_lanes<Double4, Int4>(t31);
  const Int4 p1 = (m23 <= m12) & (m23 <= m31);
  const Int4 p2 = ~p1 & ~(m12 <= m31);
  const Double4 ax = select(p1, x23, select(p2, x31, x12));
  const Double4 ay = select(p1, y23, select(p2, y31, y12));
  const Double4 bx = select(p1, x31, select(p2, x12, x23));
  const Double4 by = select(p1, y31, select(p2, y12, y23));
  const Double4 cx = select(p1, x12, select(p2, x23, x31));
  const Double4 cy = select(p1, y12, select(p2, y23, y31));
  const Double4 d_near = (cx - ax) * (ay - by) - (cy - ay) * (ax - bx);
  const double n1 = x1 * x1 + y1 * y1, n3 = x3 * x3 + y3 * y3;
  const Double4 d_far = -(t12 + t31) * n1 - (t23 + t31) * n3 + 2.0 * t31 * dot - 2.0 * cross;
  const Double4 terms = abs_lanes<Double4, Int4>(t12 + t31) * n1 +
                        abs_lanes<Double4, Int4>(t23 + t31) * n3 +
                        2.0 * abs_lanes<Double4, Int4>(t31 * dot) + 2.0 * std::fabs(cross);
  const Double4 m_min = select(m12 < m23, select(m12 < m31, m12, m31), select(m23 < m31, m23, m31));
  const Int4 far = (m_min >= kFarCot) & (m_min * abs_lanes<Double4, Int4>(d_far) >= terms);
  const Double4 d = select(far, d_far, d_near);
  const double tol2 = options.singular_tolerance * options.singular_tolerance * scale2;
  const Double4 cosecants2 = (1.0 + t12 * t12) * (1.0 + t23 * t23) * (1.0 + t31 * t31);
  f.ok &= d * d > tol2 * tol2 * cosecants2;
  f.ok &= ~((m12 >= kSingularCot) & (m23 >= kSingularCot) & (m31 >= kSingularCot));
  const Double4 vx = y12 - y23;
  const Double4 vy = x23 - x12;
  const Double4 inv_d = 1.0 / d;
  f.x = b[1].x + (k31 * vx) / d;
  f.y = b[1].y + (k31 * vy) / d;
  // towards_b2 * v: v with its sign flipped where k31' and D agree in sign.
  const Int4 flip =
      ~(std::bit_cast<Int4>(k31) ^ std::bit_cast<Int4>(d)) & detail::sign_mask<Int4>();
  const Double4 ux = std::bit_cast<Double4>(std::bit_cast<Int4>(vx) ^ flip);
  const Double4 uy = std::bit_cast<Double4>(std::bit_cast<Int4>(vy) ^ flip);
  f.theta = detail::atan2_lanes<Double4, Int4>(uy, ux, &f.ok) - z1;
  f.reliability = abs_lanes<Double4, Int4>(inv_d);
  return f;
}
#endif

}  // namespace

SETLOC_PLANAR_CLONES
void total_batch(const Beacons& b, std::span<const Bearings> z, std::span<Fix> fixes,
                 const FixOptions& options) {
#if defined(__GNUC__)
  detail::solve_in_lanes(b, z, fixes, options, &total, &total_lanes);
#else
  detail::solve_in_lanes(b, z, fixes, options, &total, nullptr);
#endif
}

}  // namespace setloc::planar
