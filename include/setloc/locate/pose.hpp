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

#include "setloc/eigen.hpp"
#include "setloc/locate/distance_box.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"
#include "setloc/se3.hpp"

namespace setloc {

// vehicle_T_sensor of the mounting (the scene's sensor_in_vehicle).
Pose vehicle_T_sensor(const Mounting& m);

// The measured unit vector of a direction (no error bounds).
Eigen::Vector3d unit_vector(const Direction& d);

// world_T_sensor for distances r and an association; beacon k is at r_k u_{m_k}.
Pose world_T_sensor_from_distances(const std::array<Eigen::Vector3d, 3>& beacons,
                                   const std::array<Eigen::Vector3d, 3>& directions,
                                   const Association& m, const Eigen::Vector3d& r);

// world_T_vehicle = world_T_sensor * (vehicle_T_sensor)^-1.
Pose world_T_vehicle(const Pose& world_T_sensor, const Mounting& mounting);

// Newton-Raphson on a = g(r) (Bouvet & Garcia 2001, eq. 7) with g_p = (r_i^2 + r_j^2 - d_p^2) /
// (r_i r_j) over the beacon pairs p. Converges to |dr| <= 1e-13 |r| or fails
// (singular Jacobian, r leaving r > 0, no convergence in max_iterations).
struct NewtonOptions {
  int max_iterations = 60;
};
std::optional<Eigen::Vector3d> newton_distances(const Eigen::Vector3d& a, const Eigen::Vector3d& d2,
                                                Eigen::Vector3d r0,
                                                const NewtonOptions& options = {});

// newton_distances from r0, kept only when the root lies in `hull` (to within 1e-6 r + 1e-9, the
// hull's bounds being outward-rounded): the polished distances of a candidate, or nothing when
// Newton fails or leaves the candidate's box.
std::optional<Eigen::Vector3d> newton_distances_in(const Eigen::Vector3d& a,
                                                   const Eigen::Vector3d& d2,
                                                   const Eigen::Vector3d& r0,
                                                   const DistanceBox& hull);

// g(r) and its Jacobian, in point arithmetic.
Eigen::Vector3d distance_equations(const Eigen::Vector3d& r, const Eigen::Vector3d& d2);
Eigen::Matrix3d distance_jacobian(const Eigen::Vector3d& r, const Eigen::Vector3d& d2);

}  // namespace setloc
