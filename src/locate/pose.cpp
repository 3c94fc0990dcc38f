#include "setloc/locate/pose.hpp"

#include <cmath>
#include <numbers>

namespace setloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Columns: x towards p1 from p0, z normal to the plane of the three, y = z x x.
Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                               const Eigen::Vector3d& p2) {
  const Eigen::Vector3d x = (p1 - p0).normalized();
  const Eigen::Vector3d z = x.cross(p2 - p0).normalized();
  Eigen::Matrix3d f;
  f.col(0) = x;
  f.col(1) = z.cross(x);
  f.col(2) = z;
  return f;
}

}  // namespace

Pose vehicle_T_sensor(const Mounting& m) { return Pose::from_rpy_deg(m.rpy_deg, m.translation); }

Eigen::Vector3d unit_vector(const Direction& d) {
  const double a = d.azimuth_deg * kDeg, e = d.elevation_deg * kDeg;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

Pose world_T_sensor_from_distances(const std::array<Eigen::Vector3d, 3>& beacons,
                                   const std::array<Eigen::Vector3d, 3>& directions,
                                   const Association& m, const Eigen::Vector3d& r) {
  std::array<Eigen::Vector3d, 3> p;
  for (int k = 0; k < 3; ++k) p[k] = r[k] * directions[m[k]].normalized();
  const Pose world_T_beacons(triangle_frame(beacons[0], beacons[1], beacons[2]), beacons[0]);
  const Pose sensor_T_beacons(triangle_frame(p[0], p[1], p[2]), p[0]);
  return world_T_beacons * sensor_T_beacons.inverse();
}

Pose world_T_vehicle(const Pose& world_T_sensor, const Mounting& mounting) {
  return world_T_sensor * vehicle_T_sensor(mounting).inverse();
}

Eigen::Vector3d distance_equations(const Eigen::Vector3d& r, const Eigen::Vector3d& d2) {
  Eigen::Vector3d g;
  for (int p = 0; p < 3; ++p) {
    const double ri = r[kBeaconPairs[p][0]], rj = r[kBeaconPairs[p][1]];
    g[p] = (ri * ri + rj * rj - d2[p]) / (ri * rj);
  }
  return g;
}

Eigen::Matrix3d distance_jacobian(const Eigen::Vector3d& r, const Eigen::Vector3d& d2) {
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int p = 0; p < 3; ++p) {
    const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
    const double ri = r[i], rj = r[j];
    J(p, i) = (ri * ri - rj * rj + d2[p]) / (ri * ri * rj);
    J(p, j) = (rj * rj - ri * ri + d2[p]) / (rj * rj * ri);
  }
  return J;
}

std::optional<Eigen::Vector3d> newton_distances(const Eigen::Vector3d& a, const Eigen::Vector3d& d2,
                                                Eigen::Vector3d r, const NewtonOptions& options) {
  // Near the danger cylinder J is nearly singular and steps stall well above
  // 1e-13 |r| while the residual is already at rounding level: accept the
  // best iterate whose residual is at that level.
  const double residual_floor = 1e-14 * (1.0 + a.cwiseAbs().maxCoeff());
  std::optional<Eigen::Vector3d> best;
  double best_residual = residual_floor;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::Vector3d f = distance_equations(r, d2) - a;
    if (!f.allFinite()) break;
    const double residual = f.cwiseAbs().maxCoeff();
    if (residual <= best_residual) {
      best_residual = residual;
      best = r;
    }
    const auto lu = distance_jacobian(r, d2).fullPivLu();
    if (!lu.isInvertible()) break;
    const Eigen::Vector3d step = lu.solve(f);
    if (!step.allFinite()) break;
    double t = 1.0;  // damp a step that would leave r > 0
    while (((r - t * step).array() <= 0.0).any() && t > 1e-6) t *= 0.5;
    r -= t * step;
    if (t == 1.0 && step.norm() <= 1e-13 * r.norm()) return r;
  }
  return best;
}

std::optional<Eigen::Vector3d> newton_distances_in(const Eigen::Vector3d& a,
                                                   const Eigen::Vector3d& d2,
                                                   const Eigen::Vector3d& r0,
                                                   const DistanceBox& hull) {
  const auto polished = newton_distances(a, d2, r0);
  if (!polished) return std::nullopt;
  for (int k = 0; k < 3; ++k) {
    const double slack = 1e-6 * (*polished)[k] + 1e-9;
    if (!(hull[k].lo() - slack <= (*polished)[k] && (*polished)[k] <= hull[k].hi() + slack))
      return std::nullopt;
  }
  return polished;
}

}  // namespace setloc
