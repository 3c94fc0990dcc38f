// One distance equation of Bouvet & Garcia 2001 (eq. 4): d^2 = r_i^2 + r_j^2 - a r_i r_j,
// for some a in [a] and d^2 in [d2], with r_i, r_j > 0. Equivalently
// g(r_i, r_j) = (r_i^2 + r_j^2 - d^2) / (r_i r_j) lies in [a]. Both functions
// below are exact up to outward rounding: they evaluate g and the constraint's
// boundary curves at the few points where extrema can occur, never the naive
// interval extension.
#pragma once

#include "setloc/interval.hpp"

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

}  // namespace setloc
