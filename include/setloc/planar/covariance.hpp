// First-order error propagation of a planar fix (Kelly 2004, eq. 10):
// z = h(x) with z the three bearings lambda_i = atan2(y_i - y, x_i - x) - theta
// and x = (x, y, theta), H = dh/dx, and C_x = (H^T C_z^-1 H)^-1 with
// C_z = sigma^2 I. H does not depend on theta.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "setloc/eigen.hpp"
#include "setloc/planar/fix.hpp"

namespace setloc::planar {

// H at a position: rows are beacons, columns (x, y, theta); row i is
// ((y_i - y) / r_i^2, -(x_i - x) / r_i^2, -1). Not finite on a beacon.
Eigen::Matrix3d bearing_jacobian(const Beacons& beacons, double x, double y);

// Covariance of (x, y, theta) for a bearing standard deviation sigma (rad);
// empty where the solvers report kSingular or kInvalid for the exact bearings
// of this position (on the circle, on the line of collinear beacons, on a
// beacon: the same FixOptions), or for a sigma that is negative or not finite.
std::optional<Eigen::Matrix3d> fix_covariance(const Beacons& beacons, double x, double y,
                                              double sigma_bearing, const FixOptions& options = {});

}  // namespace setloc::planar
