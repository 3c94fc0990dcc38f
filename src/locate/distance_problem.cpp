#include "distance_problem.hpp"

#include <cmath>

namespace setloc::locate_detail {

DistanceSystem distance_system(const std::array<Interval, 3>& a, const std::array<Interval, 3>& d2) {
  DistanceSystem s;
  for (int p = 0; p < 3; ++p) s.c[p] = {a[p], d2[p]};
  return s;
}

Box3 range_box(const Scene& scene) {
  return Box3::filled(hull(decimal(scene.range_min), decimal(scene.range_max)));
}

Interval odometry_interval(double odometry, double odometry_error) {
  return decimal(odometry) + decimal_bound(odometry_error);
}

Box3 predict(const Box3& r, const std::array<Interval, 3>& c, const Interval& delta,
             const Interval& alpha) {
  const Interval non_negative(0.0, detail::kInf);
  Box3 out;
  for (int k = 0; k < 3; ++k) {
    // 1 - c^2 >= 0 in exact arithmetic; rounding may leave a negative lower
    // bound, which is dropped. A negative delta (the odometry's bound reaching
    // below 0) is a move backwards, for which the formula holds as well.
    const Interval rr = sqrt(sqr(r[k] - delta * c[k]) +
                             sqr(delta) * intersect(Interval(1.0) - sqr(c[k]), non_negative));
    out[k] = intersect(rr + alpha, non_negative);
  }
  return out;
}

void DistanceContractor::contract(Box3& x) const {
  for (int round = 0; round < 4; ++round) {
    bool shrunk = false;
    for (int p = 0; p < 3; ++p) {
      const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
      for (int side = 0; side < 2; ++side) {
        const int u = side ? j : i, v = side ? i : j;
        const Interval before = x[u];
        x[u] = project_distance(x[u], x[v], s_.c[p]);
        if (x[u].is_empty()) {
          x = Box3::empty();
          return;
        }
        if (x[u].width() < 0.9 * before.width()) shrunk = true;
      }
    }
    if (!shrunk) return;
  }
}

sivia::Verdict DistanceTest::test(const Box3& x) const {
  // The contractor has already removed what the equations exclude; what is
  // left to decide is "inside". A box is not inside when g differs by more
  // than the width of [a] between two of its corners: a cheap point check
  // that skips the exact range for almost every box of a thin solution set
  // (a wrong guess here only costs a bisection, never the guarantee).
  for (int p = 0; p < 3; ++p) {
    const Interval& ri = x[kBeaconPairs[p][0]];
    const Interval& rj = x[kBeaconPairs[p][1]];
    const double d2 = s_.c[p].d2.mid();
    auto g = [d2](double a, double b) { return (a * a + b * b - d2) / (a * b); };
    const double g1 = g(ri.lo(), rj.lo()), g2 = g(ri.hi(), rj.hi()), g3 = g(ri.lo(), rj.hi()),
                 g4 = g(ri.hi(), rj.lo());
    const double spread = std::fmax(std::fmax(g1, g2), std::fmax(g3, g4)) -
                          std::fmin(std::fmin(g1, g2), std::fmin(g3, g4));
    if (spread > s_.c[p].a.width()) return sivia::Verdict::kUnknown;
  }
  bool inside = true;
  for (int p = 0; p < 3; ++p) {
    const Interval g = g_range(x[kBeaconPairs[p][0]], x[kBeaconPairs[p][1]], s_.c[p].d2);
    if (!g.intersects(s_.c[p].a)) return sivia::Verdict::kOutside;
    if (!g.subset_of(s_.c[p].a)) inside = false;
  }
  return inside ? sivia::Verdict::kInside : sivia::Verdict::kUnknown;
}

sivia::Verdict NaturalDistanceTest::test(const Box3& x) const {
  bool inside = true;
  for (int p = 0; p < 3; ++p) {
    const Interval& ri = x[kBeaconPairs[p][0]];
    const Interval& rj = x[kBeaconPairs[p][1]];
    const Interval g = ri / rj + rj / ri - s_.c[p].d2 / (ri * rj);
    if (!g.intersects(s_.c[p].a)) return sivia::Verdict::kOutside;
    if (!g.subset_of(s_.c[p].a)) inside = false;
  }
  return inside ? sivia::Verdict::kInside : sivia::Verdict::kUnknown;
}

void UnionOfBoxesContractor::contract(Box3& x) const {
  Box3 h = Box3::empty();
  for (const Box3& b : *boxes_) {
    const Box3 y = intersect(x, b);
    if (!y.is_empty()) h = hull(h, y);
  }
  x = h;
}

sivia::Verdict UnionOfBoxesTest::test(const Box3& x) const {
  bool meets = false;
  for (const Box3& b : *boxes_) {
    if (x.subset_of(b)) return sivia::Verdict::kInside;
    if (!meets && x.intersects(b)) meets = true;
  }
  return meets ? sivia::Verdict::kUnknown : sivia::Verdict::kOutside;
}

}  // namespace setloc::locate_detail
