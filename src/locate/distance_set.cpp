#include "setloc/locate/distance_set.hpp"

#include <cmath>
#include <type_traits>
#include <vector>

#include "setloc/measurement.hpp"
#include "sivia/expr.hpp"
#include "sivia/fast_interval.hpp"

namespace setloc {

namespace {

using sivia::down;
using sivia::down_nonneg;
using sivia::up;
using sivia::up_nonneg;
using sivia::Verdict;
using Ring = DistanceSet::Ring;

// The per-box steps are inlined into separate(): they are most of the paver's time.
#define SETLOC_HOT inline __attribute__((always_inline))

// Whether the fast steps apply: every bound positive and small enough for every square and product
// of the ring to stay within sivia::kFastBound.
SETLOC_HOT bool fast_box(const DistanceBox& r) {
  for (int k = 0; k < 3; ++k)
    if (!(r[k].lo() > 0.0 && r[k].hi() <= 0x1p250)) return false;
  return true;
}

// Bounds of u² = (x + y)² and v² = (x − y)² over the box, outward (fast_box holds).
struct Squares {
  double ul, uh, vl, vh, u2l, u2h, v2l, v2h;
  SETLOC_HOT Squares(const Interval& x, const Interval& y) {
    ul = down_nonneg(x.lo() + y.lo());
    uh = up_nonneg(x.hi() + y.hi());
    vl = down(x.lo() - y.hi());
    vh = up(x.hi() - y.lo());
    u2l = down_nonneg(ul * ul);
    u2h = up_nonneg(uh * uh);
    sivia::sqr_bounds(vl, vh, &v2l, &v2h);
  }
};

// Every point of the box (through its squares) is in the ring: inside the outer ellipse at its
// widest (coefficients at their upper bounds) and outside the inner one at its narrowest.
SETLOC_HOT bool ring_holds(const Ring& q, const Squares& s) {
  const double qh_hi = up_nonneg(up_nonneg(q.c1h_hi * s.u2h) + up_nonneg(q.c2h_hi * s.v2h));
  const double ql_lo = down(down_nonneg(q.c1l_lo * s.u2l) + down_nonneg(q.c2l_lo * s.v2l));
  return qh_hi <= q.d2_hi && ql_lo >= q.d2_lo;
}

// No point of the box is in the ring.
SETLOC_HOT bool ring_misses(const Ring& q, const Squares& s) {
  const double qh_lo = down(down_nonneg(q.c1h_lo * s.u2l) + down_nonneg(q.c2h_lo * s.v2l));
  const double ql_hi = up_nonneg(up_nonneg(q.c1l_hi * s.u2h) + up_nonneg(q.c2l_hi * s.v2h));
  return qh_lo > q.d2_hi || ql_hi < q.d2_lo;
}

// The ring test with the core's operators, for any box in [0, +∞]³.
Verdict core_verdict(const std::array<Ring, 3>& rings, const DistanceBox& r) {
  bool inside = true;
  for (const Ring& q : rings) {
    const Interval u2 = sqr(r[q.i] + r[q.j]);
    const Interval v2 = sqr(r[q.i] - r[q.j]);
    const Interval q_hi = Interval(q.c1h_lo, q.c1h_hi) * u2 + Interval(q.c2h_lo, q.c2h_hi) * v2;
    const Interval q_lo = Interval(q.c1l_lo, q.c1l_hi) * u2 + Interval(q.c2l_lo, q.c2l_hi) * v2;
    if (q_hi.lo() > q.d2_hi || q_lo.hi() < q.d2_lo) return Verdict::kOutside;
    if (!(q_hi.hi() <= q.d2_hi && q_lo.lo() >= q.d2_lo)) inside = false;
  }
  return inside ? Verdict::kInside : Verdict::kUnknown;
}

// The ring test in fast steps (fast_box holds) on the pairs not already known to hold the box.
SETLOC_HOT Verdict fast_verdict(const std::array<Ring, 3>& rings, const DistanceBox& r,
                                const std::array<bool, 3>& held) {
  bool inside = true;
  for (int n = 0; n < 3; ++n) {
    if (held[n]) continue;
    const Ring& q = rings[n];
    const Squares s(r[q.i], r[q.j]);
    if (ring_misses(q, s)) return Verdict::kOutside;
    if (inside) inside = ring_holds(q, s);
  }
  return inside ? Verdict::kInside : Verdict::kUnknown;
}

// [lo, hi] narrowed to |w| <= sqrt(max2) and, when min2 > 0, |w| >= sqrt(min2); false if nothing
// is left (max2 < 0: no w at all).
SETLOC_HOT bool narrow_to_ring(double* lo, double* hi, double w2_lo, double w2_hi, double min2,
                               double max2) {
  if (max2 < 0.0) return false;
  if (w2_hi > max2) {
    const double s = up_nonneg(sivia::sqrt_rn(max2));
    *lo = *lo > -s ? *lo : -s;
    *hi = *hi < s ? *hi : s;
  }
  if (min2 > 0.0 && w2_lo < min2) {
    const double t = down_nonneg(sivia::sqrt_rn(min2));
    if (*lo > -t) *lo = *lo > t ? *lo : t;   // the negative half-line is gone
    if (*hi < t) *hi = *hi < -t ? *hi : -t;  // the positive half-line is gone
  }
  return *lo <= *hi;
}

// The ring's projection on u given v, then on v given the new u (both axis-aligned), mapped back
// through x = (u + v) / 2, y = (u − v) / 2. s: the squares of (x, y). False when nothing is left.
SETLOC_HOT bool project_ring(const Ring& q, const Squares& s, Interval* x, Interval* y) {
  double ul = s.ul, uh = s.uh, vl = s.vl, vh = s.vh;
  // c1 u² <= d²_hi − c2_hi v² and c1 u² >= d²_lo − c2_lo v², then the same with u, v swapped.
  const double nu_max = up(q.d2_hi - down_nonneg(q.c2h_lo * s.v2l));
  const double nu_min = down(q.d2_lo - up_nonneg(q.c2l_hi * s.v2h));
  const double u_max2 = nu_max < 0.0 ? -1.0 : up_nonneg(nu_max * q.inv_c1h);
  const double u_min2 = nu_min > 0.0 ? down_nonneg(nu_min * q.inv_c1l) : 0.0;
  if (!narrow_to_ring(&ul, &uh, s.u2l, s.u2h, u_min2, u_max2)) return false;
  const double u2l = ul >= 0.0 ? down_nonneg(ul * ul) : 0.0;
  const double u2h = up_nonneg(uh * uh > ul * ul ? uh * uh : ul * ul);
  const double nv_max = up(q.d2_hi - down_nonneg(q.c1h_lo * u2l));
  const double nv_min = down(q.d2_lo - up_nonneg(q.c1l_hi * u2h));
  const double v_max2 = nv_max < 0.0 ? -1.0 : up_nonneg(nv_max * q.inv_c2h);
  const double v_min2 = nv_min > 0.0 ? down_nonneg(nv_min * q.inv_c2l) : 0.0;
  if (!narrow_to_ring(&vl, &vh, s.v2l, s.v2h, v_min2, v_max2)) return false;
  const double xl = down(down(ul + vl) * 0.5), xh = up(up(uh + vh) * 0.5);
  const double yl = down(down(ul - vh) * 0.5), yh = up(up(uh - vl) * 0.5);
  *x = Interval(x->lo() > xl ? x->lo() : xl, x->hi() < xh ? x->hi() : xh);
  *y = Interval(y->lo() > yl ? y->lo() : yl, y->hi() < yh ? y->hi() : yh);
  return !x->is_empty() && !y->is_empty();
}

Ring make_ring(int i, int j, const Interval& a_in, const Interval& d2) {
  const Interval a = intersect(a_in, Interval(-2.0, 2.0));
  if (a.is_empty() || d2.is_empty()) {
    // No cosine can satisfy the pair: a ring that every box misses.
    Ring none{};
    none.i = i;
    none.j = j;
    none.d2_lo = detail::kInf;
    none.d2_hi = -detail::kInf;
    none.ellipses = false;
    return none;
  }
  const Interval two(2.0), four(4.0), one(1.0);
  const Interval c1h = (two - Interval(a.hi())) / four;
  const Interval c2h = (two + Interval(a.hi())) / four;
  const Interval c1l = (two - Interval(a.lo())) / four;
  const Interval c2l = (two + Interval(a.lo())) / four;
  Ring q;
  q.i = i;
  q.j = j;
  q.c1h_lo = c1h.lo();
  q.c1h_hi = c1h.hi();
  q.c2h_lo = c2h.lo();
  q.c2h_hi = c2h.hi();
  q.c1l_lo = c1l.lo();
  q.c1l_hi = c1l.hi();
  q.c2l_lo = c2l.lo();
  q.c2l_hi = c2l.hi();
  q.d2_lo = d2.lo();
  q.d2_hi = d2.hi();
  q.ellipses = c1h.lo() > 0.0 && c2h.lo() > 0.0 && c1l.lo() > 0.0 && c2l.lo() > 0.0;
  // Only used when the ellipses are proper (every divisor > 0).
  q.inv_c1h = q.ellipses ? (one / Interval(c1h.lo())).hi() : 0.0;
  q.inv_c2h = q.ellipses ? (one / Interval(c2h.lo())).hi() : 0.0;
  q.inv_c1l = q.ellipses ? (one / Interval(c1l.hi())).lo() : 0.0;
  q.inv_c2l = q.ellipses ? (one / Interval(c2l.hi())).lo() : 0.0;
  return q;
}

// The exact projection of each equation on both of its variables (distance_constraint.cpp, which
// takes r = 0 as a limit), until no width shrinks by more than 10% (at most 4 rounds). With kFast
// (every projection takes the fast steps on r, and so on every box inside it) the projections are
// idempotent for fixed inputs, so one whose two distances are unchanged since it last ran is
// skipped: it would return its input.
template <bool kFast>
void exact_rounds(const std::array<DistanceProjection, 3>& projections, DistanceBox& r,
                  const std::array<bool, 3>& held) {
  using Zero = std::integral_constant<int, 0>;
  using One = std::integral_constant<int, 1>;
  using Two = std::integral_constant<int, 2>;
  std::array<unsigned, 3> changes{};              // of each distance so far
  std::array<std::array<unsigned, 2>, 6> ran_at;  // changes of (u, v) when each projection ran
  for (auto& at : ran_at) at = {~0u, ~0u};
  for (int round = 0; round < 4; ++round) {
    bool shrunk = false;
    // r[u] from r[v] by pair p's equation (u its side's distance); false when nothing is left.
    const auto step = [&](auto pair, auto side) {
      constexpr int p = decltype(pair)::value, s = decltype(side)::value;
      constexpr int u = kBeaconPairs[p][s], v = kBeaconPairs[p][1 - s];
      std::array<unsigned, 2>& at = ran_at[2 * p + s];
      if (kFast && at[0] == changes[u] && at[1] == changes[v]) return true;
      const Interval before = r[u];
      r[u] = kFast ? projections[p].fast_steps(r[u], r[v]) : projections[p](r[u], r[v]);
      if (r[u].is_empty()) return false;
      if (!(r[u] == before)) ++changes[u];
      at = {changes[u], changes[v]};
      if (r[u].width() < 0.9 * before.width()) shrunk = true;
      return true;
    };
    const auto both_sides = [&](auto pair) {
      return held[decltype(pair)::value] || (step(pair, Zero{}) && step(pair, One{}));
    };
    if (!(both_sides(Zero{}) && both_sides(One{}) && both_sides(Two{}))) {
      r = DistanceBox::empty();
      return;
    }
    if (!shrunk) return;
  }
}

#undef SETLOC_HOT

}  // namespace

DistanceSet::DistanceSet(const IVector3& a, const IVector3& d2, Projection projection)
    : projection_(projection) {
  for (int p = 0; p < 3; ++p) {
    constraints_[p] = {intersect(a[p], Interval(-2.0, 2.0)), d2[p]};
    projections_[p] = DistanceProjection(constraints_[p]);
    rings_[p] = make_ring(kBeaconPairs[p][0], kBeaconPairs[p][1], a[p], d2[p]);
  }
  fast_projections_ = projections_[0].constraint_is_fast() &&
                      projections_[1].constraint_is_fast() && projections_[2].constraint_is_fast();
}

Verdict DistanceSet::test(const DistanceBox& r) const {
  if (r.is_empty()) return Verdict::kOutside;
  return fast_box(r) ? fast_verdict(rings_, r, {}) : core_verdict(rings_, r);
}

// Boxes touching 0 (a sensor next to a beacon) or beyond the fast range take the projections with
// the core's operators where they need them, and every projection every round.
void DistanceSet::contract_exact(DistanceBox& r, const std::array<bool, 3>& held) const {
  if (fast_projections_ && DistanceProjection::in_fast_range(r))
    exact_rounds<true>(projections_, r, held);
  else
    exact_rounds<false>(projections_, r, held);
}

void DistanceSet::contract(DistanceBox& r) const {
  if (r.is_empty()) return;
  if (!fast_box(r)) {
    contract_exact(r);
    return;
  }
  std::array<bool, 3> held{};
  for (int n = 0; n < 3; ++n) {
    const Ring& q = rings_[n];
    if (!q.ellipses) continue;
    const Squares s(r[q.i], r[q.j]);
    held[n] = ring_holds(q, s);
    if (held[n]) continue;
    if (!project_ring(q, s, &r[q.i], &r[q.j])) {
      r = DistanceBox::empty();
      return;
    }
  }
  if (projection_ == Projection::kRingThenExact && !r.is_empty()) contract_exact(r, held);
}

Verdict DistanceSet::separate(DistanceBox& r) const {
  if (r.is_empty()) return Verdict::kOutside;
  if (!fast_box(r)) {
    contract_exact(r);
    return r.is_empty() ? Verdict::kOutside : core_verdict(rings_, r);
  }
  // A pair whose ring holds the box before its projection holds the projected box too (every
  // bound of the check is monotonic in the box), so it is not tested again.
  std::array<bool, 3> held{};
  for (int n = 0; n < 3; ++n) {
    const Ring& q = rings_[n];
    const Squares s(r[q.i], r[q.j]);
    held[n] = ring_holds(q, s);
    if (held[n] || !q.ellipses) continue;
    if (!project_ring(q, s, &r[q.i], &r[q.j])) return Verdict::kOutside;
  }
  if (projection_ == Projection::kRing) return fast_verdict(rings_, r, held);
  // No test between the two projections: it leaves nearly every box undecided, and one after
  // both gives what it would have given. On a box the test puts inside, the exact projection
  // finds every edge feasible and returns the box as it is; on one it puts outside, the exact
  // projection empties it or keeps a part that the test (monotonic in the box) puts outside too.
  contract_exact(r, held);
  if (r.is_empty()) return Verdict::kOutside;
  return fast_verdict(rings_, r, held);  // r is within the box fast_box() took
}

Verdict NaturalDistanceTest::test(const DistanceBox& r) const {
  bool inside = true;
  for (int p = 0; p < 3; ++p) {
    const Interval& ri = r[kBeaconPairs[p][0]];
    const Interval& rj = r[kBeaconPairs[p][1]];
    const Interval g = ri / rj + rj / ri - constraints_[p].d2 / (ri * rj);
    if (!g.intersects(constraints_[p].a)) return Verdict::kOutside;
    if (!g.subset_of(constraints_[p].a)) inside = false;
  }
  return inside ? Verdict::kInside : Verdict::kUnknown;
}

DistanceSet distance_set(const Scene& scene, int stop, const Association& m,
                         DistanceSet::Projection projection) {
  return DistanceSet(stop_intervals(scene.stops.at(stop), scene).for_association(m),
                     squared_beacon_distances(scene), projection);
}

sivia::Hc4<3> distance_hc4(const DistanceSet& set) {
  sivia::Tape tape(3);
  std::vector<sivia::ExprConstraint> cs;
  for (int p = 0; p < 3; ++p) {
    const sivia::Term ri = tape.var(kBeaconPairs[p][0]);
    const sivia::Term rj = tape.var(kBeaconPairs[p][1]);
    const DistanceConstraint& c = set.constraints()[p];
    cs.push_back({sqr(ri) + sqr(rj) - c.a * ri * rj, c.d2});
  }
  return sivia::Hc4<3>(tape, cs);
}

}  // namespace setloc
