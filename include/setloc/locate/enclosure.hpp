// Guaranteed enclosure of the vehicle pose over a box of distances: every pose
// whose distances r lie in [r] and whose directions lie in the measurement
// boxes is inside. Built with the frames of eq. 6 in interval arithmetic:
// world_R_sensor = world_R_B * sensor_R_B^T, sensor position = B_1 - world_R_sensor P_1.
#pragma once

#include <array>

#include "setloc/interval.hpp"
#include "setloc/interval_matrix.hpp"
#include "setloc/locate/distance_box.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"

namespace setloc {

struct PoseEnclosure {
  IVector3 position;         // origin of F_M in F0
  IMatrix3 rotation;         // world_R_vehicle
  IVector3 rpy_deg;          // roll, pitch, yaw (each within [-180, 180])
  IVector3 sensor_position;  // origin of F_S in F0
  IMatrix3 world_R_sensor;
};

// Survey and target errors (Scene::beacon_error, Scene::target_error) the enclosure holds too.
struct BeaconUncertainty {
  std::array<double, 3> beacon_error{};  // bound on each coordinate of beacon k, metres
  double target_error = 0.0;             // bound on the sighted point's distance to its beacon
};

// What every enclosure of a scene shares, built once: the beacons' triangle frame F_B (origin
// B1, e1 towards B2, e3 normal to the beacon plane, e2 = e3 x e1; world_R_beacons has the
// columns e1, e2, e3) with the trilateration constants in it, over every beacon position within
// beacon_error, and the mounting.
struct EnclosureFrames {
  IVector3 b1;
  IMatrix3 world_R_beacons;
  Interval d12sq, d12;  // |B2 - B1|^2, |B2 - B1|
  Interval p, q;        // B3 - B1 = p e1 + q e2
  Interval v3sq;        // |B3 - B1|^2
  IMatrix3 sensor_R_vehicle;
  IVector3 sensor_t_vehicle;  // origin of F_M in F_S
  double target_error = 0.0;
};

EnclosureFrames enclosure_frames(const std::array<Eigen::Vector3d, 3>& beacons,
                                 const Mounting& mounting,
                                 const BeaconUncertainty& uncertainty = {});

// Every pose of association m with distances in r and directions in the boxes (the file's
// first comment). The sensor position is empty only when the box is proven to hold no pose (no
// real solution of the trilateration, or the rotation's and the distances' positions disjoint);
// a part that went through an indeterminate form is bounded instead (a rotation entry by
// [-1, 1], the position by the other estimate or |C - B1| <= r1), never NaN.
PoseEnclosure enclose_pose(const EnclosureFrames& frames,
                           const std::array<DirectionBox, 3>& directions, const Association& m,
                           const DistanceBox& r);

// Hull of two enclosures (component of several boxes).
PoseEnclosure hull(const PoseEnclosure& a, const PoseEnclosure& b);

}  // namespace setloc
