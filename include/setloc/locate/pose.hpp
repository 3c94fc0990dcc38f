// The 6-DoF pose from the sensor-beacon distances (Bouvet & Garcia 2001, eq. 6):
// world_T_vehicle = world_T_beacons * (sensor_T_beacons)^-1 * sensor_T_vehicle,
// where F_B is the frame on the three beacons (origin B1, x towards B2, z normal
// to the beacon plane), built once from the world positions and once from the
// sensor-frame points r_k u_k. Rotations are orthonormal by construction.
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"

namespace setloc {

struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // origin of F_M in F0
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // world_R_vehicle (0_R_M)
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();       // R = Rz(yaw) Ry(pitch) Rx(roll)
  Eigen::Quaterniond quaternion = Eigen::Quaterniond::Identity();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  // distances to beacons 1, 2, 3
  Association association{0, 1, 2};
};

// R = Rz(yaw) Ry(pitch) Rx(roll) for rpy = [roll, pitch, yaw] in degrees, and back
// (yaw and roll in (-180, 180], pitch in [-90, 90]).
Eigen::Matrix3d rotation_from_rpy_deg(const Eigen::Vector3d& rpy_deg);
Eigen::Vector3d rpy_deg_from_rotation(const Eigen::Matrix3d& R);

Eigen::Isometry3d vehicle_T_sensor(const Mounting& m);

// The measured unit vector of a direction (no error bounds).
Eigen::Vector3d unit_vector(const Direction& d);

// world_T_sensor for distances r and an association; beacon k is at r_k u_{m_k}.
Eigen::Isometry3d world_T_sensor_from_distances(const std::array<Eigen::Vector3d, 3>& beacons,
                                                const std::array<Eigen::Vector3d, 3>& directions,
                                                const Association& m, const Eigen::Vector3d& r);

Pose vehicle_pose(const Eigen::Isometry3d& world_T_sensor, const Mounting& mounting,
                  const Eigen::Vector3d& r, const Association& m);

// Newton-Raphson on a = g(r) (Bouvet & Garcia 2001, eq. 7) with g_p = (r_i^2 + r_j^2 - d_p^2) /
// (r_i r_j) over the beacon pairs p. Converges to |dr| <= 1e-13 |r| or fails
// (singular Jacobian, r leaving r > 0, no convergence in max_iterations).
struct NewtonOptions {
  int max_iterations = 60;
};
std::optional<Eigen::Vector3d> newton_distances(const Eigen::Vector3d& a, const Eigen::Vector3d& d2,
                                                Eigen::Vector3d r0,
                                                const NewtonOptions& options = {});

// g(r) and its Jacobian, in point arithmetic.
Eigen::Vector3d distance_equations(const Eigen::Vector3d& r, const Eigen::Vector3d& d2);
Eigen::Matrix3d distance_jacobian(const Eigen::Vector3d& r, const Eigen::Vector3d& d2);

}  // namespace setloc
