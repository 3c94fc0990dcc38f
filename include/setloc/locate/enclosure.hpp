// Guaranteed enclosure of the vehicle pose over a box of distances: every pose
// whose distances r lie in [r] and whose directions lie in the measurement
// boxes is inside. Built with the frames of eq. 6 in interval arithmetic:
// world_R_sensor = world_R_B * sensor_R_B^T, sensor position = B_1 - world_R_sensor P_1.
#pragma once

#include <array>

#include "setloc/interval.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"

namespace setloc {

using IVec3 = std::array<Interval, 3>;
using IMat3 = std::array<IVec3, 3>;  // row by row

struct PoseEnclosure {
  IVec3 position;  // origin of F_M in F0
  IMat3 rotation;  // world_R_vehicle
  IVec3 rpy_deg;   // roll, pitch, yaw (each within [-180, 180])
};

// Survey and target errors (Scene::beacon_error, Scene::target_error) the enclosure holds too.
struct BeaconUncertainty {
  std::array<double, 3> beacon_error{};  // bound on each coordinate of beacon k, metres
  double target_error = 0.0;             // bound on the sighted point's distance to its beacon
};

PoseEnclosure enclose_pose(const std::array<Eigen::Vector3d, 3>& beacons,
                           const std::array<DirectionBox, 3>& directions, const Association& m,
                           const IVec3& r, const Mounting& mounting,
                           const BeaconUncertainty& uncertainty = {});

// Hull of two enclosures (component of several boxes).
PoseEnclosure hull(const PoseEnclosure& a, const PoseEnclosure& b);

}  // namespace setloc
