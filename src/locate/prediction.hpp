// The boxes the engine's pavings start from (private to the engine): the search
// box of stop 0, and the prediction of a candidate's boxes to the next stop.
// The distance set they are intersected with is include/setloc/locate/distance_set.hpp.
#pragma once

#include "setloc/interval.hpp"
#include "setloc/interval_matrix.hpp"
#include "setloc/locate/distance_box.hpp"
#include "setloc/scene.hpp"

namespace setloc::locate_detail {

// The search box of stop 0, [range_min, range_max]^3 as decimals (outward).
DistanceBox range_box(const Scene& scene);

// The travelled distance within its bound, both read as decimals (outward).
Interval odometry_interval(double odometry, double odometry_error);

// Prediction (eq. 13): every r' = |B_k - C'| for a sensor C' reached from a
// sensor C with distances r in [r] by a straight move delta in [delta] along
// its xS axis plus a drift of length <= alpha.hi: with c_k = cos(l) cos(s) of
// beacon k's direction at C, r' = sqrt(r^2 + delta^2 - 2 c_k delta r) + alpha,
// written as sqrt((r - delta c_k)^2 + delta^2 (1 - c_k^2)) so that r appears
// once, and kept in [0, +inf): a distance may reach 0 (the sensor next to a
// beacon). Domain: [r] in [0, +inf], [c] in [-1, 1], any [delta] (a negative
// delta is a move backwards).
DistanceBox predict(const DistanceBox& r, const IVector3& c, const Interval& delta,
                    const Interval& alpha);

}  // namespace setloc::locate_detail
