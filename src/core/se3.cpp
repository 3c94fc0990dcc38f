#include "setloc/se3.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace setloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrap180(double deg) {
  if (deg <= -180.0) deg += 360.0;
  if (deg > 180.0) deg -= 360.0;
  return deg;
}

}  // namespace

Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2] * kDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy[1] * kDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0] * kDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Roll from the last row, then pitch and yaw from R Rx(roll)^T = Rz(yaw) Ry(pitch), whose second
// column is (-sin yaw, cos yaw, 0) and last row (-sin pitch, 0, cos pitch): the three angles
// rebuild R to rounding at any pitch. Near gimbal lock roll alone is ill-determined, and yaw takes
// what it leaves; at the lock within rounding (|cos pitch| = |(R21, R22)| of a few ulps, pitch
// within 1e-13 degrees of 90) roll is 0 and the whole turn is in yaw.
Eigen::Vector3d rpy_deg_from_rotation(const Eigen::Matrix3d& R) {
  constexpr double kLock = 4.0 * std::numeric_limits<double>::epsilon();
  const double roll = std::hypot(R(2, 1), R(2, 2)) <= kLock ? 0.0 : std::atan2(R(2, 1), R(2, 2));
  const double c = std::cos(roll), s = std::sin(roll);
  const double m01 = R(0, 1) * c - R(0, 2) * s, m11 = R(1, 1) * c - R(1, 2) * s;
  const double m22 = R(2, 1) * s + R(2, 2) * c;
  const double yaw = std::atan2(-m01, m11);
  const double pitch = std::atan2(-R(2, 0), m22);
  return {wrap180(roll / kDeg), std::clamp(pitch / kDeg, -90.0, 90.0), wrap180(yaw / kDeg)};
}

}  // namespace setloc
