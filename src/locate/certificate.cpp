#include "setloc/locate/certificate.hpp"

#include <optional>

#include <Eigen/LU>

#include "setloc/interval_matrix.hpp"
#include "setloc/locate/pose.hpp"
#include "setloc/measurement.hpp"

namespace setloc {

const char* to_string(Uniqueness u) {
  switch (u) {
    case Uniqueness::kProven:
      return "proven";
    case Uniqueness::kNoSolution:
      return "no_solution";
    case Uniqueness::kUnproven:
      return "unproven";
    case Uniqueness::kNotChecked:
      return "not_checked";
  }
  return "unproven";
}

namespace {

enum class Step { kInside, kDisjoint, kUndecided };

Eigen::Vector3d mid(const IVector3& x) { return {x[0].mid(), x[1].mid(), x[2].mid()}; }

// Y ~ J(mid [x])^-1 in point arithmetic (any Y keeps the test sound: every zero in [x] lies in
// K([x]) for every Y, and K([x]) inside [x] makes Y regular); none when singular. The cofactor
// form of the 3 x 3 inverse, cheaper than an LU factorisation.
std::optional<Eigen::Matrix3d> preconditioner(const IVector3& x, const IVector3& d2) {
  const Eigen::Matrix3d J = distance_jacobian(mid(x), mid(d2));
  Eigen::Matrix3d Y;
  bool invertible = false;
  J.computeInverseWithCheck(Y, invertible, 0.0);
  if (!invertible || !Y.allFinite()) return std::nullopt;
  return Y;
}

// J([x]) of g (pose.hpp, distance_jacobian) in interval arithmetic.
IMatrix3 interval_jacobian(const IVector3& x, const IVector3& d2) {
  const Interval x2[3] = {sqr(x[0]), sqr(x[1]), sqr(x[2])};  // each square once
  IMatrix3 J = IMatrix3::Zero();
  for (int p = 0; p < 3; ++p) {
    const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
    J(p, i) = (x2[i] - x2[j] + d2[p]) / (x2[i] * x[j]);
    J(p, j) = (x2[j] - x2[i] + d2[p]) / (x2[j] * x[i]);
  }
  return J;
}

// The part of a Krawczyk step that depends on [x] alone, not on [a]: the midpoint m, g(m) (so
// that F(m, [a]) = g(m) - [a]), the preconditioner Y and E ([x] - m) with E = I - Y J([x]). The
// steps on one box for several pieces of [a], and the test that J is regular there, share it (the
// same values as computing it for each, bit for bit).
struct LinearPart {
  bool ok = false;  // Y exists
  Eigen::Vector3d m;
  IVector3 g_m;
  Eigen::Matrix3d Y;
  IMatrix3 E;
  IVector3 spread;  // E ([x] - m)
};

LinearPart linear_part(const IVector3& x, const IVector3& d2) {
  LinearPart p;
  const auto Y = preconditioner(x, d2);
  if (!Y) return p;
  p.ok = true;
  p.Y = *Y;
  p.m = mid(x);
  for (int q = 0; q < 3; ++q) {
    const Interval mi(p.m[kBeaconPairs[q][0]]), mj(p.m[kBeaconPairs[q][1]]);
    p.g_m[q] = (sqr(mi) + sqr(mj) - d2[q]) / (mi * mj);
  }
  // Y is a point matrix: its products take point_times(), the bounds of Y.cast<Interval>() * ...
  // bit for bit.
  p.E = IMatrix3::Identity() - point_times(p.Y, interval_jacobian(x, d2));
  p.spread = p.E * (x - ivector(p.m));
  return p;
}

// One Krawczyk step on [x], whose linear part is p: K([x]) in *k; kInside when K lies in the
// interior.
Step krawczyk_step(const LinearPart& p, const IVector3& x, const IVector3& a, IVector3* k) {
  if (!p.ok) return Step::kUndecided;
  const IVector3 f = p.g_m - a;  // F(m, [a]) in interval arithmetic
  *k = ivector(p.m) - point_times(p.Y, f) + p.spread;
  bool inside = true, disjoint = false;
  for (int r = 0; r < 3; ++r) {
    if (!(*k)[r].interior_subset_of(x[r])) inside = false;
    if (!(*k)[r].intersects(x[r])) disjoint = true;
  }
  if (disjoint) return Step::kDisjoint;
  return inside ? Step::kInside : Step::kUndecided;
}

// ||I - Y J([x])||_inf < 1 with Y = J(mid)^-1: every matrix of J([x]) is
// regular, so g is one-to-one on the convex box [x] (mean value theorem, row by row).
bool jacobian_regular(const LinearPart& p) {
  if (!p.ok) return false;
  for (int r = 0; r < 3; ++r) {
    Interval row_sum(0.0);
    for (int c = 0; c < 3; ++c) row_sum += Interval(p.E(r, c).mag());
    if (!(row_sum.hi() < 1.0)) return false;
  }
  return true;
}

IVector3 intersect(const IVector3& a, const IVector3& b) {
  return {intersect(a[0], b[0]), intersect(a[1], b[1]), intersect(a[2], b[2])};
}

// Existence of a solution in [x] (linear part p) for every a in [a], by Krawczyk on pieces of
// [a]: each piece gets a box around its own solution, inside [x].
bool exists_for_every_a(const LinearPart& p, const IVector3& x, const IVector3& a,
                        const IVector3& d2, int depth) {
  IVector3 k;
  if (krawczyk_step(p, x, a, &k) == Step::kInside) return true;
  if (depth == 0) return false;
  // Split the widest a, shrink [x] around each half's solutions.
  int w = 0;
  for (int i = 1; i < 3; ++i)
    if (a[i].width() > a[w].width()) w = i;
  for (int half = 0; half < 2; ++half) {
    IVector3 ah = a;
    ah[w] = half ? Interval(a[w].mid(), a[w].hi()) : Interval(a[w].lo(), a[w].mid());
    IVector3 xh = x;
    LinearPart own;
    const LinearPart* ph = &p;  // of xh
    bool ok = false;
    for (int iteration = 0; iteration < 8; ++iteration) {
      const Step st = krawczyk_step(*ph, xh, ah, &k);
      if (st == Step::kInside) ok = true;
      if (st == Step::kDisjoint) return false;
      if (ok) break;
      const IVector3 next = intersect(k, xh);
      // A step on the same box gives the same K: the iterations left would repeat this one.
      if (next == xh) break;
      xh = next;
      own = linear_part(xh, d2);
      ph = &own;
    }
    if (!ok && !exists_for_every_a(*ph, xh, ah, d2, depth - 1)) return false;
  }
  return true;
}

}  // namespace

Uniqueness krawczyk_distances(const DistanceBox& x0, const IVector3& a, const IVector3& d2) {
  for (const Interval& xi : x0.intervals()) {
    if (xi.is_empty() || !(xi.lo() > 0.0) || !xi.is_bounded()) return Uniqueness::kUnproven;
  }
  // Every solution in [x] lies in K([x]), so [x] <- K([x]) ∩ [x] keeps them
  // all; K inside the interior of the current [x] then proves exactly one,
  // which is the only one of [x0].
  IVector3 x{x0[0], x0[1], x0[2]}, k;
  LinearPart p = linear_part(x, d2);  // of x
  for (int iteration = 0; iteration < 12; ++iteration) {
    const Step s = krawczyk_step(p, x, a, &k);
    if (s == Step::kInside) return Uniqueness::kProven;
    if (s == Step::kDisjoint) return Uniqueness::kNoSolution;
    bool progress = false;
    const IVector3 next = intersect(k, x);
    for (int i = 0; i < 3; ++i)
      if (next[i].width() < 0.9 * x[i].width()) progress = true;
    if (!(next == x)) p = linear_part(next, d2);
    x = next;
    if (!progress) break;
  }
  // Wide, ill-conditioned components: one-to-one on the whole box, and a
  // solution for every piece of [a].
  if (jacobian_regular(p) && exists_for_every_a(p, x, a, d2, 6)) return Uniqueness::kProven;
  return Uniqueness::kUnproven;
}

}  // namespace setloc
