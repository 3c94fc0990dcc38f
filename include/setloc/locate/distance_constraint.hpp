// One distance equation of Bouvet & Garcia 2001 (eq. 4): d^2 = r_i^2 + r_j^2 - a r_i r_j,
// for some a in [a] and d^2 in [d2], with r_i, r_j > 0. Equivalently
// g(r_i, r_j) = (r_i^2 + r_j^2 - d^2) / (r_i r_j) lies in [a]. Both functions
// below are exact up to outward rounding: they evaluate g and the constraint's
// boundary curves at the few points where extrema can occur, never the naive
// interval extension.
#pragma once

#include "setloc/interval.hpp"
#include "setloc/locate/distance_box.hpp"

namespace setloc {

struct DistanceConstraint {
  Interval a;   // 2 cos(angle between the two measured directions), within [-2, 2]
  Interval d2;  // squared distance between the two beacons
};

// The range of g over the box [ri] x [rj] (ri, rj > 0) for d^2 in [d2].
Interval g_range(const Interval& ri, const Interval& rj, const Interval& d2);

// The smallest interval holding every r_i in [ri] for which some r_j in [rj]
// satisfies the constraint (the exact projection, outward rounded); empty if none.
Interval project_distance(const Interval& ri, const Interval& rj, const DistanceConstraint& c);

// project_distance() in branch-free outward steps on plain doubles where every
// bound of the boxes lies in [2^-200, 2^200] and d^2 in [2^-400, 2^400] (the
// same candidates, each bound rounded outward; within a few ulps of it);
// elsewhere project_distance() itself.
Interval project_distance_fast(const Interval& ri, const Interval& rj, const DistanceConstraint& c);

// project_distance_fast() for one constraint, with what depends on the constraint alone computed
// once: [a] within [-2, 2], the midpoint of [d2] and the vertical tangents of the two boundary
// curves. The results are those of project_distance_fast(), bit for bit.
class DistanceProjection {
 public:
  DistanceProjection() = default;  // of no constraint: every projection is empty
  explicit DistanceProjection(const DistanceConstraint& c);

  // project_distance_fast(ri, rj, c).
  Interval operator()(const Interval& ri, const Interval& rj) const;

  // operator() where fast_on() holds for a box that contains [ri] x [rj] (both non-empty): the
  // same result, without the checks that choose the steps.
  Interval fast_steps(const Interval& ri, const Interval& rj) const;

  // Whether every projection among the distances of r takes the fast steps. There, for a fixed
  // [rj], a projection is idempotent: p(p(ri, rj), rj) == p(ri, rj), bit for bit (each of its
  // candidates depends on [rj] and lies within its result).
  bool fast_on(const DistanceBox& r) const { return fast_ && in_fast_range(r); }

  // The two halves of fast_on(): the constraint allows the fast steps, and every bound of the box
  // lies in [kFastMin, kFastMax].
  bool constraint_is_fast() const { return fast_; }
  static constexpr double kFastMin = 0x1p-200, kFastMax = 0x1p200;
  static bool in_fast_range(const DistanceBox& r) {
    for (int k = 0; k < 3; ++k)
      if (!(r[k].lo() >= kFastMin && r[k].hi() <= kFastMax)) return false;
    return true;
  }

  // The tangent x* = 2 sqrt(D / (4 - A^2)), y* = A x* / 2 of one curve, as outward bounds.
  struct Tangent {
    bool exists = false;  // 0 < A < 2
    double xs_lo = 0.0, xs_hi = 0.0, ys_lo = 0.0, ys_hi = 0.0;
  };

 private:
  DistanceConstraint c_{Interval::empty(), Interval::empty()};
  bool fast_ = false;  // [d2] and [a] allow the fast steps
  double a_lo_ = 0.0, a_hi_ = 0.0, d2_mid_ = 0.0;
  // Bounds inside [a] by a margin that covers a product's rounding: the cheap test of a point
  // compares g's numerator with a_lo_in_ and a_hi_in_ times its denominator, no division.
  double a_lo_in_ = 0.0, a_hi_in_ = 0.0;
  Tangent tangent_hi_, tangent_lo_;  // the curves g = a_hi at d2_hi and g = a_lo at d2_lo
};

}  // namespace setloc
