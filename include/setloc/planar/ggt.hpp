// Improved Generalized Geometric Triangulation (Esteves, Carvalho & Couto 2006,
// Fig. 2, steps 1-21 with step 14): (x, y, theta) of a robot from
// the bearings of three beacons at known positions, by tan(tau) = num / den
// (step 11), tau the angle at beacon 1 from the ray away from beacon 2 to the
// direction robot -> beacon 1. Any beacon order, the collinear configurations
// included; the step-14 case (robot on the line through beacons 1 and 2,
// beyond beacon 1) is solved. Singular geometry (FixOptions) gives
// FixStatus::kSingular, never NaN.
#pragma once

#include <span>

#include "setloc/planar/fix.hpp"

namespace setloc::planar {

// Fig. 2 restated with vectors: tau as the direction (den, num) with the signs
// of steps 11-14, sines of sums as products, no square root, one division;
// sin/cos of lambda12 and lambda31 (together) and one atan2 for theta.
Fix ggt(const Beacons& beacons, const Bearings& bearings, const FixOptions& options = {});

// fixes[n] = ggt(beacons, bearings[n], options), bit for bit, for every n,
// four fixes at a time in the lanes of a vector. Throws InvalidInput
// (setloc/error.hpp) unless fixes.size() == bearings.size().
void ggt_batch(const Beacons& beacons, std::span<const Bearings> bearings, std::span<Fix> fixes,
               const FixOptions& options = {});

// The same algorithm step by step in degrees with the trigonometric functions
// of Fig. 2, kept as the reference the fast ggt() is tested against.
Fix ggt_reference(const Beacons& beacons, const Bearings& bearings, const FixOptions& options = {});

}  // namespace setloc::planar
