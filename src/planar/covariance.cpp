// Kelly's eq. 10 for three bearings: H is square, so (H^T C_z^-1 H)^-1 =
// sigma^2 H^-1 H^-T, which avoids squaring the condition number of H.
#include "setloc/planar/covariance.hpp"

#include <cmath>

#include <Eigen/LU>

#include "scene.hpp"

namespace setloc::planar {

Eigen::Matrix3d bearing_jacobian(const Beacons& beacons, double x, double y) {
  Eigen::Matrix3d h;
  for (int i = 0; i < 3; ++i) {
    const double dx = beacons[i].x - x;
    const double dy = beacons[i].y - y;
    const double r2 = dx * dx + dy * dy;
    h(i, 0) = dy / r2;
    h(i, 1) = -dx / r2;
    h(i, 2) = -1.0;
  }
  return h;
}

std::optional<Eigen::Matrix3d> fix_covariance(const Beacons& beacons, double x, double y,
                                              double sigma_bearing, const FixOptions& options) {
  if (!(sigma_bearing >= 0.0 && std::isfinite(sigma_bearing) && std::isfinite(x) &&
        std::isfinite(y))) {
    return std::nullopt;
  }
  Bearings z{};  // the exact bearings at heading 0
  for (int i = 0; i < 3; ++i) z[i] = std::atan2(beacons[i].y - y, beacons[i].x - x);
  const double scale2 = detail::checked_scale_squared(beacons, z, options);
  if (scale2 == 0.0 || detail::near_a_beacon(beacons, x, y, scale2, options)) {
    return std::nullopt;
  }
  // The solvers' singular test (FixOptions) on these bearings.
  const double s23 = std::sin(z[2] - z[1]);
  const double s12 = std::sin(z[1] - z[0]);
  const double c31 = std::cos(z[0] - z[2]);
  const double s31 = std::sin(z[0] - z[2]);
  const double x1 = beacons[0].x - beacons[1].x, y1 = beacons[0].y - beacons[1].y;
  const double x3 = beacons[2].x - beacons[1].x, y3 = beacons[2].y - beacons[1].y;
  const double wx = s23 * x1 + s12 * (c31 * x3 - s31 * y3);
  const double wy = s23 * y1 + s12 * (s31 * x3 + c31 * y3);
  const double tol = options.singular_tolerance;
  if (!(wx * wx + wy * wy > tol * tol * scale2)) return std::nullopt;

  const Eigen::Matrix3d h_inv = bearing_jacobian(beacons, x, y).inverse();
  if (!h_inv.allFinite()) return std::nullopt;
  return Eigen::Matrix3d(sigma_bearing * sigma_bearing * h_inv * h_inv.transpose());
}

}  // namespace setloc::planar
