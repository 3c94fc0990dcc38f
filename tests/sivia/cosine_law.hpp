// Test and benchmark problem, the real workload of the 3-D localisation: the distances
// r = (r1, r2, r3) from a sensor to three beacons given [a_ij], twice the cosines of the angles
// between the measured directions (Bouvet & Garcia 2001, eqs. 4, 5, 9):
//   r_i² + r_j² - a r_i r_j = d_ij² for some a ∈ [a_ij], d² ∈ [d_ij²], pairs (1,2), (2,3), (3,1).
// With r > 0 the term is decreasing in a, so the constraint is the ring between two ellipses,
// Q(a_hi) <= d²_hi and Q(a_lo) >= d²_lo; in u = r_i + r_j, v = r_i - r_j the ellipses are
// axis-aligned, Q(a) = ((2 - a) u² + (2 + a) v²) / 4, which both the test and the contractor use.
// Preconditions: boxes in (0, inf)³; [a] within [-2, 2].
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "setloc/interval.hpp"
#include "sivia/box.hpp"
#include "sivia/expr.hpp"
#include "sivia/fast_interval.hpp"
#include "sivia/hc4.hpp"
#include "sivia/inclusion_test.hpp"

namespace setloc::sivia::testing {

struct CosineLawPair {
  int i = 0;
  int j = 1;
  Interval a;   // 2 cos(angle between the directions to beacons i and j)
  Interval d2;  // squared distance between the beacons
};

struct CosineLawProblem {
  std::array<CosineLawPair, 3> pairs;
  std::array<double, 3> truth{};  // the true distances (inside every guaranteed result)
  Box<3> initial = Box<3>::filled(Interval(1.0, 200.0));
};

// Three beacons about 30 m apart seen from about 50 m by a theodolite at the origin; the measured
// azimuths and elevations are the true ones plus a seeded uniform error within ±noise_arcsec, and
// the intervals are the measurements ± noise_arcsec (so they hold the truth). `association` gives
// the measurement taken for each beacon (Bouvet & Garcia 2001, eq. 11); only the identity holds the
// truth.
inline CosineLawProblem make_cosine_law_problem(std::uint64_t seed, double noise_arcsec = 100.0,
                                                std::array<int, 3> association = {0, 1, 2}) {
  const std::array<std::array<double, 3>, 3> beacons = {
      {{48.0, 3.0, 16.0}, {52.0, 17.0, -7.0}, {46.0, -14.0, -9.0}}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Interval error = arcsec_to_rad(Interval(-noise_arcsec, noise_arcsec));
  // Slightly inside the bound, so that rounding the simulated error cannot cross it.
  const double arcsec = 0.999 * pi().mid() / 648000.0;
  CosineLawProblem p;
  std::array<Interval, 3> cl, sl, cs, ss;
  for (int k = 0; k < 3; ++k) {
    const auto& b = beacons[k];
    p.truth[k] = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double lambda = std::atan2(b[1], b[0]) + noise_arcsec * arcsec * unit(rng);
    const double sigma =
        std::atan(b[2] / std::sqrt(b[0] * b[0] + b[1] * b[1])) + noise_arcsec * arcsec * unit(rng);
    const Interval l = Interval(lambda) + error;
    const Interval s = Interval(sigma) + error;
    cl[k] = cos(l);
    sl[k] = sin(l);
    cs[k] = cos(s);
    ss[k] = sin(s);
  }
  const std::array<std::array<int, 2>, 3> ij = {{{0, 1}, {1, 2}, {2, 0}}};
  for (int n = 0; n < 3; ++n) {
    const int i = ij[n][0];
    const int j = ij[n][1];
    CosineLawPair& q = p.pairs[n];
    q.i = i;
    q.j = j;
    // Eq. 5, with the measurements the association gives beacons i and j.
    const int mi = association[i];
    const int mj = association[j];
    q.a = Interval(2.0) *
          (cs[mi] * cl[mi] * cs[mj] * cl[mj] + cs[mi] * sl[mi] * cs[mj] * sl[mj] + ss[mi] * ss[mj]);
    q.a = intersect(q.a, Interval(-2.0, 2.0));
    q.d2 = Interval(0.0);
    for (int c = 0; c < 3; ++c) q.d2 += sqr(Interval(beacons[i][c]) - Interval(beacons[j][c]));
  }
  return p;
}

namespace detail {

// One pair's constants: Q(a) = c1(a) u² + c2(a) v², as bounds (all >= 0 for [a] in [-2, 2]).
struct RingPair {
  int i, j;
  double c1h_lo, c1h_hi, c2h_lo, c2h_hi;  // a = a_hi: Q <= d²_hi (inside the outer ellipse)
  double c1l_lo, c1l_hi, c2l_lo, c2l_hi;  // a = a_lo: Q >= d²_lo (outside the inner ellipse)
  double d2_lo, d2_hi;
  // Reciprocal bounds for the projections: inv_c1h >= 1 / c1h, inv_c1l <= 1 / c1l, ...
  double inv_c1h, inv_c2h, inv_c1l, inv_c2l;
  bool ellipses;  // every coefficient > 0: both ellipses are proper
};

inline std::array<RingPair, 3> ring_pairs(const CosineLawProblem& p) {
  std::array<RingPair, 3> r;
  for (int n = 0; n < 3; ++n) {
    const CosineLawPair& q = p.pairs[n];
    const Interval two(2.0), four(4.0);
    const Interval c1h = (two - Interval(q.a.hi())) / four;
    const Interval c2h = (two + Interval(q.a.hi())) / four;
    const Interval c1l = (two - Interval(q.a.lo())) / four;
    const Interval c2l = (two + Interval(q.a.lo())) / four;
    const Interval one(1.0);
    RingPair& out = r[n];
    out.i = q.i;
    out.j = q.j;
    out.c1h_lo = c1h.lo();
    out.c1h_hi = c1h.hi();
    out.c2h_lo = c2h.lo();
    out.c2h_hi = c2h.hi();
    out.c1l_lo = c1l.lo();
    out.c1l_hi = c1l.hi();
    out.c2l_lo = c2l.lo();
    out.c2l_hi = c2l.hi();
    out.d2_lo = q.d2.lo();
    out.d2_hi = q.d2.hi();
    out.inv_c1h = (one / Interval(c1h.lo())).hi();
    out.inv_c2h = (one / Interval(c2h.lo())).hi();
    out.inv_c1l = (one / Interval(c1l.hi())).lo();
    out.inv_c2l = (one / Interval(c2l.hi())).lo();
    out.ellipses = c1h.lo() > 0.0 && c2h.lo() > 0.0 && c1l.lo() > 0.0 && c2l.lo() > 0.0;
  }
  return r;
}

// Whether the fast bound arithmetic applies: positive, and small enough for every square and
// product to stay within kFastBound.
inline bool fast_box(const Box<3>& r) {
  for (int k = 0; k < 3; ++k)
    if (!(r[k].lo() > 0.0 && r[k].hi() <= 0x1p250)) return false;
  return true;
}

// Bounds of u² = (x + y)² and v² = (x - y)² over the box, outward rounded (fast_box holds).
struct Squares {
  double ul, uh, vl, vh, u2l, u2h, v2l, v2h;
  Squares(const Interval& x, const Interval& y) {
    ul = down_nonneg(x.lo() + y.lo());
    uh = up_nonneg(x.hi() + y.hi());
    vl = down(x.lo() - y.hi());
    vh = up(x.hi() - y.lo());
    u2l = down_nonneg(ul * ul);
    u2h = up_nonneg(uh * uh);
    if (vl >= 0.0) {
      v2l = down_nonneg(vl * vl);
      v2h = up_nonneg(vh * vh);
    } else if (vh <= 0.0) {
      v2l = down_nonneg(vh * vh);
      v2h = up_nonneg(vl * vl);
    } else {
      v2l = 0.0;
      v2h = up_nonneg(vl * vl > vh * vh ? vl * vl : vh * vh);
    }
  }
};

// Whether every point of the box (through its squares) satisfies the pair: inside the outer
// ellipse at its widest (coefficients at their upper bounds) and outside the inner one.
inline bool pair_inside(const RingPair& q, const Squares& s) {
  const double qh_hi = up_nonneg(up_nonneg(q.c1h_hi * s.u2h) + up_nonneg(q.c2h_hi * s.v2h));
  const double ql_lo = down(down_nonneg(q.c1l_lo * s.u2l) + down_nonneg(q.c2l_lo * s.v2l));
  return qh_hi <= q.d2_hi && ql_lo >= q.d2_lo;
}

// Whether no point of the box satisfies the pair. Q(a_hi) <= Q(a_lo): the ring is
// Q(a_hi) <= d²_hi and Q(a_lo) >= d²_lo.
inline bool pair_outside(const RingPair& q, const Squares& s) {
  const double qh_lo = down(down_nonneg(q.c1h_lo * s.u2l) + down_nonneg(q.c2h_lo * s.v2l));
  const double ql_hi = up_nonneg(up_nonneg(q.c1l_hi * s.u2h) + up_nonneg(q.c2l_hi * s.v2h));
  return qh_lo > q.d2_hi || ql_hi < q.d2_lo;
}

// The test with the core's operators, for any box.
inline Verdict slow_verdict(const std::array<RingPair, 3>& pairs, const Box<3>& r) {
  bool inside = true;
  for (const RingPair& q : pairs) {
    const Interval u2 = sqr(r[q.i] + r[q.j]);
    const Interval v2 = sqr(r[q.i] - r[q.j]);
    const Interval q_hi = Interval(q.c1h_lo, q.c1h_hi) * u2 + Interval(q.c2h_lo, q.c2h_hi) * v2;
    const Interval q_lo = Interval(q.c1l_lo, q.c1l_hi) * u2 + Interval(q.c2l_lo, q.c2l_hi) * v2;
    if (q_hi.lo() > q.d2_hi || q_lo.hi() < q.d2_lo) return Verdict::kOutside;
    if (!(q_hi.hi() <= q.d2_hi && q_lo.lo() >= q.d2_lo)) inside = false;
  }
  return inside ? Verdict::kInside : Verdict::kUnknown;
}

// The test with the fast steps (fast_box(r) holds), on the pairs not already known to hold the
// whole box (`held`).
inline Verdict fast_verdict(const std::array<RingPair, 3>& pairs, const Box<3>& r,
                            const std::array<bool, 3>& held = {}) {
  bool inside = true;
  for (int n = 0; n < 3; ++n) {
    if (held[n]) continue;
    const RingPair& q = pairs[n];
    const Squares s(r[q.i], r[q.j]);
    if (pair_outside(q, s)) return Verdict::kOutside;
    if (inside) inside = pair_inside(q, s);
  }
  return inside ? Verdict::kInside : Verdict::kUnknown;
}

}  // namespace detail

class CosineLawTest {
 public:
  explicit CosineLawTest(const CosineLawProblem& p) : pairs_(detail::ring_pairs(p)) {}

  Verdict test(const Box<3>& r) const {
    return detail::fast_box(r) ? detail::fast_verdict(pairs_, r) : slow_test(r);
  }

  // The same test with the core's operators, for any box.
  Verdict slow_test(const Box<3>& r) const { return detail::slow_verdict(pairs_, r); }

 private:
  std::array<detail::RingPair, 3> pairs_;
};

// Projections of the three rings in (u, v), where they are axis-aligned, then back onto
// (r_i, r_j) through r_i = (u + v) / 2, r_j = (u - v) / 2; `rounds` passes over the pairs. A pair
// whose ring holds the whole box has nothing to cut and is skipped (at fine epsilon most are).
// Also a separator (separator.hpp) of the set CosineLawTest decides: the projection, then the
// test on the pairs whose ring did not already hold the whole box.
class CosineLawContractor {
 public:
  explicit CosineLawContractor(const CosineLawProblem& p, int rounds = 1)
      : pairs_(detail::ring_pairs(p)), rounds_(rounds) {}

  void contract(Box<3>& r) const {
    if (!detail::fast_box(r)) return;  // no contraction is always correct
    for (int round = 0; round < rounds_; ++round) {
      for (const detail::RingPair& q : pairs_) {
        if (!q.ellipses) continue;
        const detail::Squares s(r[q.i], r[q.j]);
        if (detail::pair_inside(q, s)) continue;
        if (!project(q, s, &r[q.i], &r[q.j])) {
          r = Box<3>::empty();
          return;
        }
      }
    }
  }

  // contract(), then CosineLawTest's verdict on the contracted box, without testing again the
  // pairs that held the whole box before their projection (they hold the smaller box too: every
  // bound in the check is monotonic in the box). Same verdicts, hence the same paving, as
  // contract() followed by the test.
  Verdict separate(Box<3>& r) const {
    if (!detail::fast_box(r)) return detail::slow_verdict(pairs_, r);
    std::array<bool, 3> held{};
    for (int n = 0; n < 3; ++n) {
      const detail::RingPair& q = pairs_[n];
      const detail::Squares s(r[q.i], r[q.j]);
      held[n] = detail::pair_inside(q, s);
      if (held[n] || !q.ellipses) continue;
      if (!project(q, s, &r[q.i], &r[q.j])) return Verdict::kOutside;
    }
    return detail::fast_verdict(pairs_, r, held);
  }

 private:
  // [lo, hi] narrowed to |w| <= sqrt(max2) and |w| >= sqrt(min2) (when min2 > 0).
  static bool ring(double* lo, double* hi, double w2_lo, double w2_hi, double min2, double max2) {
    if (max2 < 0.0) return false;
    if (w2_hi > max2) {
      const double s = up_nonneg(std::sqrt(max2));
      *lo = *lo > -s ? *lo : -s;
      *hi = *hi < s ? *hi : s;
    }
    if (min2 > 0.0 && w2_lo < min2) {
      const double t = down_nonneg(std::sqrt(min2));
      if (*lo > -t) *lo = *lo > t ? *lo : t;   // the negative half-line is gone
      if (*hi < t) *hi = *hi < -t ? *hi : -t;  // the positive half-line is gone
    }
    return *lo <= *hi;
  }

  // s: the squares of (x, y).
  static bool project(const detail::RingPair& q, const detail::Squares& s, Interval* x,
                      Interval* y) {
    double ul = s.ul, uh = s.uh, vl = s.vl, vh = s.vh;
    // c1 u² <= d²_hi - c2_hi v² and c1 u² >= d²_lo - c2_lo v², and the same with u, v swapped.
    const double nu_max = up(q.d2_hi - down_nonneg(q.c2h_lo * s.v2l));
    const double nu_min = down(q.d2_lo - up_nonneg(q.c2l_hi * s.v2h));
    const double u_max2 = nu_max < 0.0 ? -1.0 : up_nonneg(nu_max * q.inv_c1h);
    const double u_min2 = nu_min > 0.0 ? down_nonneg(nu_min * q.inv_c1l) : 0.0;
    if (!ring(&ul, &uh, s.u2l, s.u2h, u_min2, u_max2)) return false;
    const double u2l = ul >= 0.0 ? down_nonneg(ul * ul) : 0.0;
    const double u2h = up_nonneg(uh * uh > ul * ul ? uh * uh : ul * ul);
    const double nv_max = up(q.d2_hi - down_nonneg(q.c1h_lo * u2l));
    const double nv_min = down(q.d2_lo - up_nonneg(q.c1l_hi * u2h));
    const double v_max2 = nv_max < 0.0 ? -1.0 : up_nonneg(nv_max * q.inv_c2h);
    const double v_min2 = nv_min > 0.0 ? down_nonneg(nv_min * q.inv_c2l) : 0.0;
    if (!ring(&vl, &vh, s.v2l, s.v2h, v_min2, v_max2)) return false;
    const double xl = down(down(ul + vl) * 0.5), xh = up(up(uh + vh) * 0.5);
    const double yl = down(down(ul - vh) * 0.5), yh = up(up(uh - vl) * 0.5);
    *x = Interval(x->lo() > xl ? x->lo() : xl, x->hi() < xh ? x->hi() : xh);
    *y = Interval(y->lo() > yl ? y->lo() : yl, y->hi() < yh ? y->hi() : yh);
    return !x->is_empty() && !y->is_empty();
  }

  std::array<detail::RingPair, 3> pairs_;
  int rounds_;
};

// HC4Revise on the constraints as the paper writes them: r_i² + r_j² - [a] r_i r_j ∈ [d²].
inline Hc4<3> cosine_law_hc4(const CosineLawProblem& p) {
  Tape tape(3);
  std::vector<ExprConstraint> cs;
  for (const CosineLawPair& q : p.pairs) {
    const Term ri = tape.var(q.i);
    const Term rj = tape.var(q.j);
    cs.push_back({sqr(ri) + sqr(rj) - q.a * ri * rj, q.d2});
  }
  return Hc4<3>(tape, cs);
}

// Whether the point satisfies the constraints for sure (kInside), surely not (kOutside), or is
// too close to the boundary to tell in floating point (kUnknown).
inline Verdict classify(const CosineLawTest& t, const Point<3>& p) {
  return t.test(Box<3>::point(p));
}

}  // namespace setloc::sivia::testing
