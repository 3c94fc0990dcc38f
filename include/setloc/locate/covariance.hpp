// First-order covariance of the vehicle pose of one stop, C = J C_z J^T (Kelly 2004, eq. 10,
// carried to 3-D): z = the six measured angles (azimuths of
// measurements 0, 1, 2, then their elevations, radians) and the nine beacon coordinates
// (B0 x, y, z, B1 ..., metres). The pose error is (dt, dtheta) with
// world_T_vehicle = (exp([dtheta]x) R, t + dt): the position, then a small rotation about the
// fixed world X, Y, Z axes (a left perturbation), the order of geometry_msgs/PoseWithCovariance.
// J is exact to first order: implicit differentiation of g(r) = a (pose.hpp) at the
// distances r, then of the rigid motion that carries r_k u_{m_k} onto B_k.
// A linearisation at the pose, not a guarantee: the candidate's boxes are the guarantee.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "setloc/angles.hpp"
#include "setloc/eigen.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"
#include "setloc/se3.hpp"

namespace setloc {

using PoseMatrix6 = Eigen::Matrix<double, 6, 6>;
using PoseJacobian = Eigen::Matrix<double, 6, 15>;  // d(dt, dtheta) / dz

// Standard deviations of the measured angles (independent, zero-mean), in arcseconds.
struct AngleSigmaArcsec {
  double azimuth_arcsec = 0.0;
  double elevation_arcsec = 0.0;
};

// What the covariance is computed from. By default from the scene: its `angle_sigma` (the
// datasheet's, any unit) when it has one, else each angle's bound divided by sqrt(3), the
// standard deviation of an error uniform within the bound; each beacon coordinate's
// `beacon_error` divided by sqrt(3) likewise, plus, with `target_error` e, the variance e^2 / 5
// of a sighted point uniform in the ball of radius e about its beacon (a point off its beacon by
// delta moves the directions as the beacon moved by -delta would). These fields override the
// scene's angle sigmas and beacon errors; the target's term stays.
struct CovarianceOptions {
  std::optional<AngleSigmaArcsec> angle_sigma;
  double beacon_sigma = 0.0;  // metres, each beacon coordinate, independent; 0: from the scene

  // Empty when valid; else what is wrong ("angle_sigma.azimuth: must be >= 0").
  std::string invalid_reason() const;
};

enum class CovarianceSource { kSigma, kBoundOverSqrt3 };
const char* to_string(CovarianceSource s);  // "sigma", "bound/sqrt(3)"

struct PoseCovariance {
  PoseMatrix6 matrix = PoseMatrix6::Zero();  // over x, y, z, rot X, rot Y, rot Z (world)
  CovarianceSource from = CovarianceSource::kBoundOverSqrt3;
};

// A pose with its covariance, as a navigation filter takes it (docs/handoff.md).
struct PoseWithCovariance {
  Pose world_T_vehicle;
  PoseCovariance covariance;

  // geometry_msgs/Pose orientation (x, y, z, w; w >= 0) and the row-major 36 numbers of
  // PoseWithCovariance.covariance; the world frame is the scene's (REP-103: ENU, z up).
  std::array<double, 4> orientation_xyzw() const;
  std::array<double, 36> ros_covariance() const;
};

// J for beacon k seen as measurement m[k] at distances r (a root of g(r) = a for the stop's
// measured angles); empty where the distance equations or the beacons' frame are singular.
std::optional<PoseJacobian> pose_jacobian(const std::array<Eigen::Vector3d, 3>& beacons,
                                          const Stop& stop, const Association& m,
                                          const Eigen::Vector3d& r, const Mounting& mounting);

// The covariance of stop `stop`'s pose for association m, linearised at the root of g(r) = a
// for the measured angles that Newton reaches from r (r itself when it is a root), or at r when
// Newton finds none; empty only where J is singular. Throws InvalidInput for invalid options or no
// such stop.
std::optional<PoseCovariance> pose_covariance(const Scene& scene, int stop, const Association& m,
                                              const Eigen::Vector3d& r,
                                              const CovarianceOptions& options = {});

}  // namespace setloc
