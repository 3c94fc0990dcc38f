// Checks around the planar solvers (ggt.hpp, total.hpp) shared by `setloc triangulate` and the
// Python module's triangulate(), so that both reject the same beacons and mark the same rows.
#pragma once

#include <cmath>
#include <string>

#include "setloc/planar/fix.hpp"

namespace setloc::planar {

// The range of the beacons' scale S (the largest distance between two beacons) the solvers
// accept: they compute S and its powers up to the sixth as normal doubles.
inline constexpr double kMinBeaconScale = 1e-30;
inline constexpr double kMaxBeaconScale = 1e30;

// Throws InvalidInput(where, reason) (setloc/error.hpp) for beacons that would make every fix
// invalid: a coordinate that is not finite, two beacons that coincide or are closer than
// options.coincident_tolerance * S, two beacons farther apart than a double can hold, or a
// scale S outside [kMinBeaconScale, kMaxBeaconScale]. The reason names the beacons from 1, as
// in "beacons 1 and 2 coincide".
void check_beacons(const Beacons& beacons, const std::string& where,
                   const FixOptions& options = {});

// The bearing of beacon k (0, 1, 2) as seen from the fix, in radians (not wrapped).
inline double bearing_from_fix(const Beacons& beacons, const Fix& fix, int k) {
  return std::atan2(beacons[k].y - fix.y, beacons[k].x - fix.x) - fix.theta;
}

// The index (0, 1, 2) of the first beacon whose bearing seen from the fix differs from the
// measured one by more than a quarter turn, or -1 if none does. Call it on a kOk fix. The solvers
// intersect full circles, which hold the points that see two beacons at an angle or at that
// angle less half a turn: a fix then reproduces each bearing exactly (up to rounding), or half a
// turn off when no pose gives these bearings; such a fix is no fix (the row is invalid). A
// quarter turn parts the two cases with room. One atan2 and sign tests: cheap next to a fix.
// Any finite bearings; (-2 pi, 2 pi), as from std::fmod of degrees, takes the fast path.
int unseen_bearing(const Beacons& beacons, const Fix& fix, const Bearings& measured);

}  // namespace setloc::planar
