#include "setloc/locate/distance_constraint.hpp"

#include <cmath>
#include <limits>

#include "sivia/fast_interval.hpp"

namespace setloc {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();

// The range of h(t) = g(c, t) = t / c + (c^2 - D) / (c t) over t in [r], for the
// point c >= 0 and D in [D] (D > 0), on the closure of the domain t, c > 0:
// - c > 0: h is increasing when c^2 <= D, else convex with its minimum
//   2 sqrt(c^2 - D) / c at t = sqrt(c^2 - D); its maximum is at an end point.
//   As t -> 0, h -> +inf when c^2 > D, -inf when c^2 < D, and 0 when c^2 = D
//   (then h = t / c).
// - c = 0 (the sensor at beacon i): g is unbounded next to the edge. As c -> 0,
//   h -> +inf where t^2 > D and -inf where t^2 < D, and near t^2 = D every
//   value is reached: the range is the whole line when some t in [r] has t^2
//   in [D].
// A limit +inf (-inf) is returned as [max double, +inf] ([-inf, -max double]),
// so that the result is never empty and hulls keep it.
Interval edge_range(double c, const Interval& r, const Interval& D) {
  if (r.is_empty() || D.is_empty()) return Interval::empty();
  if (!std::isfinite(c) || !r.is_bounded()) return Interval::entire();
  if (c == 0.0) {
    const Interval t2 = sqr(r);
    if (t2.intersects(D)) return Interval::entire();
    return t2.lo() > D.hi() ? Interval(kMax, detail::kInf) : Interval(-detail::kInf, -kMax);
  }
  const Interval ci(c);
  const Interval c2 = sqr(ci);
  // At a point t > 0: (t^2 + c^2 - D) / (c t), one division (t is a point, so
  // no dependency is lost by the rewriting).
  auto h = [&](double t, double dd) {
    return (sqr(Interval(t)) + c2 - Interval(dd)) / (ci * Interval(t));
  };
  // g decreases in D: the minimum takes D's upper end, the maximum its lower end.
  const Interval kmin = c2 - Interval(D.hi()), kmax = c2 - Interval(D.lo());
  double lo = detail::kInf, hi = -detail::kInf;
  for (const double t : {r.lo(), r.hi()}) {
    if (t > 0.0) {
      lo = std::fmin(lo, h(t, D.hi()).lo());
      hi = std::fmax(hi, h(t, D.lo()).hi());
      continue;
    }
    // The limit t -> 0: +inf, -inf or 0 by the sign of c^2 - D. Where the
    // sign is not settled, the bound takes the safe side.
    if (kmin.lo() < 0.0)
      lo = -detail::kInf;
    else if (!(kmin.lo() > 0.0))
      lo = std::fmin(lo, 0.0);
    if (kmax.hi() > 0.0)
      hi = detail::kInf;
    else if (!(kmax.hi() < 0.0))
      hi = std::fmax(hi, 0.0);
  }
  if (kmin.hi() > 0.0) {
    const Interval root = sqrt(kmin);
    if (root.intersects(r)) lo = std::fmin(lo, (Interval(2.0) * root / ci).lo());
  }
  return {lo == detail::kInf ? kMax : lo, hi == -detail::kInf ? -kMax : hi};
}

// Whether the edge r_i = c, r_j in [rj] may meet the feasible region. "Yes"
// is always a safe answer (the projection then keeps the edge), so a point
// of the edge whose g, in plain doubles, falls inside [a] settles it cheaply;
// only a "no" needs the rigorous range.
bool edge_feasible(double c, const Interval& rj, const DistanceConstraint& k) {
  const double d2 = k.d2.mid();
  for (double r : {rj.lo(), rj.hi(), rj.mid()}) {
    const double g = (r * r + c * c - d2) / (c * r);
    if (k.a.lo() <= g && g <= k.a.hi()) return true;
  }
  return edge_range(c, rj, k.d2).intersects(k.a);
}

// Adds to *hull the roots x in [x] of x^2 - A y x + y^2 - D = 0 (the curve
// g(x, y) = A at D) for the point y.
void add_edge_roots(double A, const Interval& D, double y, const Interval& x, Interval* hull) {
  const Interval Ay = Interval(A) * Interval(y);
  const Interval disc = sqr(Ay) - Interval(4.0) * (sqr(Interval(y)) - D);
  if (disc.hi() < 0.0) return;
  const Interval s = sqrt(disc);
  for (const Interval& root : {(Ay + s) * Interval(0.5), (Ay - s) * Interval(0.5)}) {
    const Interval in = intersect(root, x);
    if (!in.is_empty()) *hull = hull->is_empty() ? in : setloc::hull(*hull, in);
  }
}

// Adds the point of the curve g(x, y) = A (at D) with the largest x, where its
// tangent is parallel to the y axis: x* = 2 sqrt(D / (4 - A^2)), y* = A x* / 2.
void add_tangent(double A, const Interval& D, const Interval& x, const Interval& y,
                 Interval* hull) {
  if (!(A > 0.0 && A < 2.0)) return;
  // 4 - A^2 > 0 for every double A < 2; keep the bound positive when rounding is not.
  const Interval q = intersect(Interval(4.0) - sqr(Interval(A)),
                               Interval(std::numeric_limits<double>::denorm_min(), detail::kInf));
  const Interval xs = Interval(2.0) * sqrt(D / q);
  const Interval ys = Interval(A) * xs * Interval(0.5);
  if (!ys.intersects(y)) return;
  const Interval in = intersect(xs, x);
  if (!in.is_empty()) *hull = hull->is_empty() ? in : setloc::hull(*hull, in);
}

// The same projection in branch-free outward steps (sivia/fast_interval.hpp) on
// plain doubles, for boxes where every bound lies in [2^-200, 2^200] and d^2 in
// [2^-400, 2^400]: every square, product and quotient below is then a normal
// double, and each step bounds the exact result as the core's operators do.
namespace fast {

using sivia::down;
using sivia::down_nonneg;
using sivia::up;
using sivia::up_nonneg;

constexpr double kMin = DistanceProjection::kFastMin, kMaxBound = DistanceProjection::kFastMax;
constexpr double kMinD2 = 0x1p-400, kMaxD2 = 0x1p400;

struct Range {
  double lo, hi;
  bool empty() const { return !(lo <= hi); }
};

// Every value of the fast path is finite (no NaN): plain comparisons, not libm's fmin and fmax.
#define SETLOC_HOT inline __attribute__((always_inline))

SETLOC_HOT double min(double a, double b) { return b < a ? b : a; }
SETLOC_HOT double max(double a, double b) { return b > a ? b : a; }

SETLOC_HOT void add(Range* hull, double lo, double hi) {
  if (!(lo <= hi)) return;
  if (hull->empty()) {
    *hull = {lo, hi};
    return;
  }
  hull->lo = min(hull->lo, lo);
  hull->hi = max(hull->hi, hi);
}

// One end of the range of h(t) = (t^2 + c^2 - D) / (c t) over t in [t1, t2], for the point c > 0
// and D in [d_lo, d_hi], as edge_range() gives it for t, c > 0: h decreases in D, is convex in t
// (so its maximum is at an end point) and its minimum is at an end point or, when c^2 > D, at
// t = sqrt(c^2 - D), where it is 2 sqrt(c^2 - D) / c.
SETLOC_HOT double edge_min(double c, double t1, double t2, double d_hi) {
  const double c2l = down_nonneg(c * c);
  const auto h_lo = [&](double t) {  // at D = d_hi
    const double num = down(down_nonneg(down_nonneg(t * t) + c2l) - d_hi);
    return num >= 0.0 ? down_nonneg(num / up_nonneg(c * t)) : down(num / down_nonneg(c * t));
  };
  double lo = min(h_lo(t1), h_lo(t2));
  const double k_lo = down(c2l - d_hi), k_hi = up(up_nonneg(c * c) - d_hi);
  if (k_hi > 0.0) {
    const double root_lo = k_lo > 0.0 ? down_nonneg(sivia::sqrt_rn(k_lo)) : 0.0;
    const double root_hi = up_nonneg(sivia::sqrt_rn(k_hi));
    if (root_lo <= t2 && t1 <= root_hi) lo = min(lo, down_nonneg(2.0 * root_lo / c));
  }
  return lo;
}

SETLOC_HOT double edge_max(double c, double t1, double t2, double d_lo) {
  const double c2h = up_nonneg(c * c);
  const auto h_hi = [&](double t) {  // at D = d_lo
    const double num = up(up_nonneg(up_nonneg(t * t) + c2h) - d_lo);
    return num >= 0.0 ? up_nonneg(num / down_nonneg(c * t)) : up(num / up_nonneg(c * t));
  };
  return max(h_hi(t1), h_hi(t2));
}

// d2_mid: the midpoint of [d2] (the sample points' D); a_lo_in, a_hi_in: DistanceProjection's.
// "Yes" is always safe, so the sample points are classified in plain doubles: a point whose g
// falls inside [a] answers yes, and so do two points on either side of [a], since h is
// continuous for t > 0 and takes every value between them at D = d2_mid. Only when every sample
// lies on one side does a "no" need proof, and then only that side's end of the rigorous range.
SETLOC_HOT bool edge_feasible(double c, const Interval& rj, const DistanceConstraint& k,
                              double d2_mid, double a_lo_in, double a_hi_in) {
  bool below = false, above = false;
  for (double r : {rj.lo(), rj.hi(), rj.mid()}) {
    const double num = r * r + c * c - d2_mid, den = c * r;
    const bool is_below = num < a_lo_in * den;
    const bool is_above = num > a_hi_in * den;
    if (!is_below && !is_above) return true;
    below = below || is_below;
    above = above || is_above;
    if (below && above) return true;
  }
  return above ? edge_min(c, rj.lo(), rj.hi(), k.d2.hi()) <= k.a.hi()
               : edge_max(c, rj.lo(), rj.hi(), k.d2.lo()) >= k.a.lo();
}

// The roots x in [x_lo, x_hi] of x^2 - A y x + y^2 - D = 0 for the points A, y, D.
SETLOC_HOT void add_edge_roots(double A, double D, double y, double x_lo, double x_hi,
                               Range* hull) {
  const double ay_l = down(A * y), ay_h = up(A * y);
  double ay2_l, ay2_h;
  sivia::sqr_bounds(ay_l, ay_h, &ay2_l, &ay2_h);
  const double y2_l = down_nonneg(y * y), y2_h = up_nonneg(y * y);
  // (A y)^2 - 4 (y^2 - D); the products by 4 are exact.
  const double disc_lo = down(down(ay2_l - 4.0 * y2_h) + 4.0 * D);
  const double disc_hi = up(up(ay2_h - 4.0 * y2_l) + 4.0 * D);
  if (disc_hi < 0.0) return;
  const double s_lo = disc_lo > 0.0 ? down_nonneg(sivia::sqrt_rn(disc_lo)) : 0.0;
  const double s_hi = up_nonneg(sivia::sqrt_rn(disc_hi));
  const double plus_lo = down(down(ay_l + s_lo) * 0.5), plus_hi = up(up(ay_h + s_hi) * 0.5);
  const double minus_lo = down(down(ay_l - s_hi) * 0.5), minus_hi = up(up(ay_h - s_lo) * 0.5);
  add(hull, max(plus_lo, x_lo), min(plus_hi, x_hi));
  add(hull, max(minus_lo, x_lo), min(minus_hi, x_hi));
}

// The vertical tangent x* = 2 sqrt(D / (4 - A^2)), y* = A x* / 2 of the curve, as bounds; none
// unless 0 < A < 2.
using Tangent = DistanceProjection::Tangent;

Tangent tangent(double A, double D) {
  Tangent t{};
  if (!(A > 0.0 && A < 2.0)) return t;
  const double q_lo = down(4.0 - up_nonneg(A * A)), q_hi = up(4.0 - down_nonneg(A * A));
  // 4 - A^2 > 0 for every double A < 2; a rounding that leaves no positive lower
  // bound leaves x* unbounded above.
  t.exists = true;
  t.xs_lo = 2.0 * down_nonneg(sivia::sqrt_rn(down_nonneg(D / q_hi)));
  t.xs_hi = q_lo > 0.0 ? 2.0 * up_nonneg(sivia::sqrt_rn(up_nonneg(D / q_lo))) : detail::kInf;
  t.ys_lo = down_nonneg(down_nonneg(A * t.xs_lo) * 0.5);
  t.ys_hi = t.xs_hi == detail::kInf ? detail::kInf : up_nonneg(up_nonneg(A * t.xs_hi) * 0.5);
  return t;
}

SETLOC_HOT void add_tangent(const Tangent& t, double x_lo, double x_hi, double y_lo, double y_hi,
                            Range* hull) {
  if (!t.exists || !(t.ys_lo <= y_hi && y_lo <= t.ys_hi)) return;
  add(hull, max(t.xs_lo, x_lo), min(t.xs_hi, x_hi));
}

SETLOC_HOT bool box_applies(const Interval& ri, const Interval& rj) {
  return ri.lo() >= kMin && ri.hi() <= kMaxBound && rj.lo() >= kMin && rj.hi() <= kMaxBound;
}

bool constraint_applies(const DistanceConstraint& c) {
  return c.d2.lo() >= kMinD2 && c.d2.hi() <= kMaxD2 && !c.a.is_empty();
}

#undef SETLOC_HOT

}  // namespace fast

}  // namespace

Interval g_range(const Interval& ri, const Interval& rj, const Interval& d2) {
  if (ri.is_empty() || rj.is_empty()) return Interval::empty();
  // No interior critical point (d > 0): extrema lie on the four edges (or are
  // the limits there, where an edge is r = 0).
  Interval r = hull(edge_range(ri.lo(), rj, d2), edge_range(ri.hi(), rj, d2));
  r = hull(r, edge_range(rj.lo(), ri, d2));
  return hull(r, edge_range(rj.hi(), ri, d2));
}

Interval project_distance(const Interval& ri, const Interval& rj, const DistanceConstraint& c) {
  if (ri.is_empty() || rj.is_empty()) return Interval::empty();
  const bool lo_ok = edge_feasible(ri.lo(), rj, c);
  const bool hi_ok = edge_feasible(ri.hi(), rj, c);
  if (lo_ok && hi_ok) return ri;
  // The extremes of r_i over the feasible region: a feasible box edge, a
  // crossing of a boundary curve with an edge r_j = const, or a vertical
  // tangent of a boundary curve. The boundary curves are g = a_hi at
  // d2_hi and g = a_lo at d2_lo.
  Interval out = Interval::empty();
  if (lo_ok) out = Interval(ri.lo());
  if (hi_ok) out = out.is_empty() ? Interval(ri.hi()) : hull(out, Interval(ri.hi()));
  const double a_lo = std::fmax(c.a.lo(), -2.0), a_hi = std::fmin(c.a.hi(), 2.0);
  const Interval d_lo(c.d2.lo()), d_hi(c.d2.hi());
  for (double y : {rj.lo(), rj.hi()}) {
    add_edge_roots(a_hi, d_hi, y, ri, &out);
    add_edge_roots(a_lo, d_lo, y, ri, &out);
  }
  add_tangent(a_hi, d_hi, ri, rj, &out);
  add_tangent(a_lo, d_lo, ri, rj, &out);
  return out;
}

DistanceProjection::DistanceProjection(const DistanceConstraint& c)
    : c_(c),
      fast_(fast::constraint_applies(c)),
      a_lo_(std::fmax(c.a.lo(), -2.0)),
      a_hi_(std::fmin(c.a.hi(), 2.0)),
      d2_mid_(c.d2.is_empty() ? 0.0 : c.d2.mid()) {
  if (fast_) {
    // Within [a] by more than the rounding of a product a den (den normal, below 2^400):
    // fl(a_lo_in den) >= a_lo den, fl(a_hi_in den) <= a_hi den.
    const Interval margin_lo =
        Interval(std::fabs(c.a.lo())) * Interval(0x1p-50) + Interval(0x1p-600);
    const Interval margin_hi =
        Interval(std::fabs(c.a.hi())) * Interval(0x1p-50) + Interval(0x1p-600);
    a_lo_in_ = (Interval(c.a.lo()) + margin_lo).hi();
    a_hi_in_ = (Interval(c.a.hi()) - margin_hi).lo();
    tangent_hi_ = fast::tangent(a_hi_, c.d2.hi());
    tangent_lo_ = fast::tangent(a_lo_, c.d2.lo());
  }
}

Interval DistanceProjection::operator()(const Interval& ri, const Interval& rj) const {
  if (ri.is_empty() || rj.is_empty()) return Interval::empty();
  if (!fast_ || !fast::box_applies(ri, rj)) return project_distance(ri, rj, c_);
  return fast_steps(ri, rj);
}

Interval DistanceProjection::fast_steps(const Interval& ri, const Interval& rj) const {
  const bool lo_ok = fast::edge_feasible(ri.lo(), rj, c_, d2_mid_, a_lo_in_, a_hi_in_);
  const bool hi_ok = fast::edge_feasible(ri.hi(), rj, c_, d2_mid_, a_lo_in_, a_hi_in_);
  if (lo_ok && hi_ok) return ri;
  fast::Range out{detail::kInf, -detail::kInf};
  if (lo_ok) fast::add(&out, ri.lo(), ri.lo());
  if (hi_ok) fast::add(&out, ri.hi(), ri.hi());
  for (double y : {rj.lo(), rj.hi()}) {
    fast::add_edge_roots(a_hi_, c_.d2.hi(), y, ri.lo(), ri.hi(), &out);
    fast::add_edge_roots(a_lo_, c_.d2.lo(), y, ri.lo(), ri.hi(), &out);
  }
  fast::add_tangent(tangent_hi_, ri.lo(), ri.hi(), rj.lo(), rj.hi(), &out);
  fast::add_tangent(tangent_lo_, ri.lo(), ri.hi(), rj.lo(), rj.hi(), &out);
  return out.empty() ? Interval::empty() : Interval(out.lo, out.hi);
}

Interval project_distance_fast(const Interval& ri, const Interval& rj,
                               const DistanceConstraint& c) {
  return DistanceProjection(c)(ri, rj);
}

}  // namespace setloc
