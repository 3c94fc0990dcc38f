// ToTal three-object triangulation (Pierlot & Van Droogenbroeck, "A New Three
// Object Triangulation Algorithm for Mobile Robot Positioning", IEEE T-RO 30(3),
// 2014): with beacon 2 as origin and T_ij = cot(lambda_j - lambda_i), the robot
// is the power centre of the three bearing circles,
// x = x2 + k31' (y12' - y23') / D, y = y2 + k31' (x23' - x12') / D; D = 0 on the
// singular circle. An infinite cotangent (robot on a line through two beacons)
// is replaced by +-kCotMax, the paper's remedy. Heading from the direction of
// beacon 2 (docs/planar.md).
#pragma once

#include <span>

#include "setloc/planar/fix.hpp"

namespace setloc::planar {

// Large enough that the replaced circle differs from the line by ~S / kCotMax,
// below rounding; small enough that D^2 and (1 + T^2)^3 stay finite.
inline constexpr double kCotMax = 1e16;

// When every |T| is at least this (the robot far away: all three bearings within 14 degrees of
// one line), D is taken in its expanded form (docs/planar.md), not as the area of the centres.
inline constexpr double kFarCot = 4.0;

// When every |T| is at least this, the fix is singular: r >~ 1e12 S, where |W| <= 1e-10 S
// (FixOptions::singular_tolerance), or every bearing difference is a multiple of pi.
inline constexpr double kSingularCot = 1e12;

Fix total(const Beacons& beacons, const Bearings& bearings, const FixOptions& options = {});

// fixes[n] = total(beacons, bearings[n], options), bit for bit, for every n,
// four fixes at a time in the lanes of a vector. Throws InvalidInput
// (setloc/error.hpp) unless fixes.size() == bearings.size().
void total_batch(const Beacons& beacons, std::span<const Bearings> bearings, std::span<Fix> fixes,
                 const FixOptions& options = {});

}  // namespace setloc::planar
