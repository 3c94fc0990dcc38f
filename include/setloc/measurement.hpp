// From measured directions with error bounds to the intervals of Bouvet & Garcia 2001:
// a_ij = 2 cos(angle between directions i and j) (eq. 5), enclosed as
// 2 [cos(s_i - s_j) - 2 cos s_i cos s_j sin^2((l_i - l_j) / 2)], which is
// eq. 5 rearranged so that each azimuth difference appears once.
#pragma once

#include <array>

#include "setloc/interval.hpp"
#include "setloc/interval_matrix.hpp"
#include "setloc/scene.hpp"

namespace setloc {

// Azimuth and elevation in radians, each within its error bound.
struct DirectionBox {
  Interval azimuth;
  Interval elevation;
};

DirectionBox direction_box(const Direction& d, double azimuth_error_arcsec,
                           double elevation_error_arcsec);

// The bounds on |error| of the horizontal and vertical directions, in radians,
// as [-b, b]: angle_error_arcsec, or bound_sigmas * angle_sigma.
struct AngleBounds {
  Interval azimuth;
  Interval elevation;
};
AngleBounds angle_bounds(const Scene& scene);

// The measured direction (its reading in the scene's conventions when it has
// one) widened by the bounds; the elevation clipped to [-pi/2, pi/2].
DirectionBox direction_box(const Direction& d, const AngleConventions& conventions,
                           const AngleBounds& bounds);

// Enclosure of the unit vector (cos s cos l, cos s sin l, sin s).
IVector3 unit_vector(const DirectionBox& d);

// Enclosure of 2 cos(angle between the two directions), within [-2, 2].
Interval two_cos_between(const DirectionBox& a, const DirectionBox& b);

// Beacon k is seen as measurement m[k] (Bouvet & Garcia 2001, eq. 11: abc, acb, ...).
using Association = std::array<int, 3>;
inline constexpr std::array<Association, 6> kAssociations = {
    {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};

// The beacon pairs of the three distance equations, in the order of a.
inline constexpr std::array<std::array<int, 2>, 3> kBeaconPairs = {{{0, 1}, {1, 2}, {2, 0}}};

// One stop's measurements as intervals: a[m][n] for measurement pairs.
struct StopIntervals {
  std::array<DirectionBox, 3> directions;
  IMatrix3 a;  // symmetric; diagonal unused

  // [a] of the three distance equations (beacon pairs kBeaconPairs) under an association.
  IVector3 for_association(const Association& m) const {
    return {a(m[0], m[1]), a(m[1], m[2]), a(m[2], m[0])};
  }
};

StopIntervals stop_intervals(const Stop& stop, const Scene& scene);

// Enclosures of d_ij^2 = |B_i - B_j|^2 for the pairs kBeaconPairs.
IVector3 squared_beacon_distances(const Scene& scene);

}  // namespace setloc
