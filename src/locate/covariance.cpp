#include "setloc/locate/covariance.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Dense>

#include "setloc/angles.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/pose.hpp"

namespace setloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kArcsec = kDeg / 3600.0;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// Columns of z: azimuth of measurement n at n, its elevation at 3 + n, beacon k's
// coordinates at 6 + 3k.
constexpr int kAzimuth = 0, kElevation = 3, kBeacon = 6;
using ZRow = Eigen::Matrix<double, 1, 15>;
using Z3 = Eigen::Matrix<double, 3, 15>;

bool valid_sigma(double s) { return std::isfinite(s) && s >= 0.0; }

}  // namespace

const char* to_string(CovarianceSource s) {
  return s == CovarianceSource::kSigma ? "sigma" : "bound/sqrt(3)";
}

std::string CovarianceOptions::invalid_reason() const {
  if (angle_sigma && !valid_sigma(angle_sigma->azimuth_arcsec))
    return "angle_sigma.azimuth: must be finite and >= 0";
  if (angle_sigma && !valid_sigma(angle_sigma->elevation_arcsec))
    return "angle_sigma.elevation: must be finite and >= 0";
  if (!valid_sigma(beacon_sigma)) return "beacon_sigma: must be finite and >= 0";
  return {};
}

std::array<double, 4> PoseWithCovariance::orientation_xyzw() const {
  const Eigen::Quaterniond q = world_T_vehicle.quaternion();
  return {q.x(), q.y(), q.z(), q.w()};
}

std::array<double, 36> PoseWithCovariance::ros_covariance() const {
  std::array<double, 36> out{};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out[6 * i + j] = covariance.matrix(i, j);
  return out;
}

std::optional<PoseJacobian> pose_jacobian(const std::array<Eigen::Vector3d, 3>& beacons,
                                          const Stop& stop, const Association& m,
                                          const Eigen::Vector3d& r, const Mounting& mounting) {
  // Unit directions and their derivatives with respect to their own azimuth and elevation.
  std::array<Eigen::Vector3d, 3> u, du_daz, du_del;
  for (int n = 0; n < 3; ++n) {
    const double az = stop.measurements[n].azimuth_deg * kDeg;
    const double el = stop.measurements[n].elevation_deg * kDeg;
    u[n] = unit_vector(stop.measurements[n]);
    du_daz[n] = {-std::cos(el) * std::sin(az), std::cos(el) * std::cos(az), 0.0};
    du_del[n] = {-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el)};
  }
  // d u_n / dz, one 3x15 block per measurement.
  std::array<Z3, 3> du;
  for (int n = 0; n < 3; ++n) {
    du[n].setZero();
    du[n].col(kAzimuth + n) = du_daz[n];
    du[n].col(kElevation + n) = du_del[n];
  }
  // g(r, d2) = a(z): G dr - diag(1 / (r_i r_j)) dd2 = da.
  Eigen::Vector3d d2;
  Z3 da, dd2;
  for (int p = 0; p < 3; ++p) {
    const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
    const Eigen::Vector3d bij = beacons[i] - beacons[j];
    d2[p] = bij.squaredNorm();
    da.row(p) = 2.0 * (u[m[j]].transpose() * du[m[i]] + u[m[i]].transpose() * du[m[j]]);
    dd2.row(p).setZero();
    dd2.row(p).segment<3>(kBeacon + 3 * i) = 2.0 * bij.transpose();
    dd2.row(p).segment<3>(kBeacon + 3 * j) = -2.0 * bij.transpose();
    dd2.row(p) /= r[i] * r[j];
  }
  const auto lu = distance_jacobian(r, d2).fullPivLu();
  if (!lu.isInvertible()) return std::nullopt;
  const Z3 dr = lu.solve(da + dd2);

  // B_k = R p_k + t with p_k = r_k u_{m_k}: to first order
  // dt - [R p_k]x dtheta = dB_k - R dp_k, nine equations for six unknowns, consistent
  // because the perturbed triangles stay congruent.
  const Pose world_T_sensor = world_T_sensor_from_distances(beacons, u, m, r);
  const Eigen::Matrix3d& R = world_T_sensor.rotation();
  Eigen::Matrix<double, 9, 6> A;
  Eigen::Matrix<double, 9, 15> b;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d q = R * (r[k] * u[m[k]]);
    A.block<3, 3>(3 * k, 0).setIdentity();
    A.block<3, 3>(3 * k, 3) = -skew(q);
    const Z3 dp = u[m[k]] * dr.row(k) + r[k] * du[m[k]];
    b.block<3, 15>(3 * k, 0) = -R * dp;
    b.block<3, 3>(3 * k, kBeacon + 3 * k) += Eigen::Matrix3d::Identity();
  }
  const auto qr = A.colPivHouseholderQr();
  if (qr.rank() < 6) return std::nullopt;
  Eigen::Matrix<double, 6, 15> J = qr.solve(b);

  // world_T_vehicle = world_T_sensor * (vehicle_T_sensor)^-1: the same rotation error, and the
  // vehicle origin w away from the sensor turns with it.
  const Eigen::Vector3d w =
      world_T_vehicle(world_T_sensor, mounting).translation() - world_T_sensor.translation();
  J.topRows<3>() -= skew(w) * J.bottomRows<3>();
  if (!J.allFinite()) return std::nullopt;
  return J;
}

std::optional<PoseCovariance> pose_covariance(const Scene& scene, int stop, const Association& m,
                                              const Eigen::Vector3d& r,
                                              const CovarianceOptions& options) {
  if (const std::string why = options.invalid_reason(); !why.empty()) throw InvalidInput(why);
  if (stop < 0 || stop >= static_cast<int>(scene.stops.size()))
    throw InvalidInput("stop", "no stop " + std::to_string(stop) + " in the scene");
  // The root of g(r) = a for the measured (central) angles nearest r.
  const Stop& s = scene.stops[stop];
  Eigen::Vector3d a, d2;
  for (int p = 0; p < 3; ++p) {
    const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
    a[p] = 2.0 * unit_vector(s.measurements[m[i]]).dot(unit_vector(s.measurements[m[j]]));
    d2[p] = (scene.beacons[i] - scene.beacons[j]).squaredNorm();
  }
  // Without a root (noisy angles whose central values no pose gives near r), the linearisation
  // is at r itself, the reported pose: every candidate's pose carries its covariance.
  const Eigen::Vector3d at = newton_distances(a, d2, r).value_or(r);
  const auto J = pose_jacobian(beacon_triple(scene), s, m, at, scene.sensor_in_vehicle);
  if (!J) return std::nullopt;
  PoseCovariance out;
  double s_az = scene.azimuth_error_arcsec / std::sqrt(3.0);
  double s_el = scene.elevation_error_arcsec / std::sqrt(3.0);
  if (options.angle_sigma) {
    out.from = CovarianceSource::kSigma;
    s_az = options.angle_sigma->azimuth_arcsec;
    s_el = options.angle_sigma->elevation_arcsec;
  } else if (scene.angle_sigma) {
    // The datasheet's sigmas in arcseconds (hz is the azimuth's, v the elevation's).
    out.from = CovarianceSource::kSigma;
    const double to_arcsec = sigma_unit_to_rad(scene.angle_sigma->unit).mid() / kArcsec;
    s_az = scene.angle_sigma->hz * to_arcsec;
    s_el = scene.angle_sigma->v * to_arcsec;
  }
  Eigen::Matrix<double, 15, 1> var;
  var.segment<3>(kAzimuth).setConstant(s_az * s_az * kArcsec * kArcsec);
  var.segment<3>(kElevation).setConstant(s_el * s_el * kArcsec * kArcsec);
  // A sighted point off its beacon by delta moves the directions as a beacon moved by -delta
  // would, with the beacon's coordinates taken as surveyed: target_error adds to the beacon
  // coordinates' variance that of a point uniform in the ball of radius e, e^2 / 5 each.
  const double target_var = scene.target_error * scene.target_error / 5.0;
  for (int k = 0; k < 3; ++k) {
    const double sb = options.beacon_sigma > 0.0 ? options.beacon_sigma
                                                 : scene.beacon_error_at(k) / std::sqrt(3.0);
    var.segment<3>(kBeacon + 3 * k).setConstant(sb * sb + target_var);
  }
  out.matrix = *J * var.asDiagonal() * J->transpose();
  out.matrix = 0.5 * (out.matrix + out.matrix.transpose()).eval();
  return out;
}

}  // namespace setloc
