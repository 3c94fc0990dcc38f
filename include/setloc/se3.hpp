// The one pose type: a rigid transform a_T_b of SE(3), named by its frames where it is held
// (world_T_vehicle, vehicle_T_sensor, sensor_T_world): x_a = a_T_b * x_b = R x_b + t.
// Composition reads left to right through the frames, a_T_c = a_T_b * b_T_c. The rotation is
// stored; roll/pitch/yaw and the quaternion are derived from it, never stored beside it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "setloc/eigen.hpp"

namespace setloc {

// R = Rz(yaw) Ry(pitch) Rx(roll) for rpy = [roll, pitch, yaw] in degrees, and back
// (yaw and roll in (-180, 180], pitch in [-90, 90]; at pitch +-90 the whole turn is in yaw).
Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg);
Eigen::Vector3d rpy_deg_from_rotation(const Eigen::Matrix3d& R);

class Pose {
 public:
  Pose() = default;  // the identity
  Pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : rotation_(rotation), translation_(translation) {}
  static Pose from_rpy_deg(const Eigen::Vector3d& rpy_deg, const Eigen::Vector3d& translation) {
    return {rotation_from_rpy_deg(rpy_deg), translation};
  }
  static Pose from_isometry(const Eigen::Isometry3d& T) { return {T.linear(), T.translation()}; }

  // a_R_b, and the origin of frame b in frame a.
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }

  Eigen::Vector3d rpy_deg() const { return rpy_deg_from_rotation(rotation_); }
  // The unit quaternion of the rotation, with w >= 0.
  Eigen::Quaterniond quaternion() const {
    Eigen::Quaterniond q = Eigen::Quaterniond(rotation_).normalized();
    if (q.w() < 0.0) q.coeffs() *= -1.0;
    return q;
  }
  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotation_;
    T.translation() = translation_;
    return T;
  }

  // b_T_a.
  Pose inverse() const {
    const Eigen::Matrix3d Rt = rotation_.transpose();
    return {Rt, -(Rt * translation_)};
  }
  // a_T_c = a_T_b * b_T_c.
  friend Pose operator*(const Pose& a_T_b, const Pose& b_T_c) {
    return {a_T_b.rotation_ * b_T_c.rotation_,
            a_T_b.rotation_ * b_T_c.translation_ + a_T_b.translation_};
  }
  // x_a from x_b.
  Eigen::Vector3d operator*(const Eigen::Vector3d& x_b) const {
    return rotation_ * x_b + translation_;
  }

 private:
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
};

}  // namespace setloc
