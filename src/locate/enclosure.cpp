#include "setloc/locate/enclosure.hpp"

#include "setloc/locate/target_error.hpp"

namespace setloc {
namespace {

IVec3 sub(const IVec3& a, const IVec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
IVec3 scale(const Interval& s, const IVec3& v) { return {s * v[0], s * v[1], s * v[2]}; }
Interval dot(const IVec3& a, const IVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
IVec3 cross(const IVec3& a, const IVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
IVec3 normalized(const IVec3& v) {
  const Interval n = sqrt(sqr(v[0]) + sqr(v[1]) + sqr(v[2]));
  // every component of a unit vector is in [-1, 1]
  const Interval unit(-1.0, 1.0);
  return {intersect(v[0] / n, unit), intersect(v[1] / n, unit), intersect(v[2] / n, unit)};
}
// A point read from the scene: each coordinate the decimal it was written as.
IVec3 point(const Eigen::Vector3d& p) { return {decimal(p[0]), decimal(p[1]), decimal(p[2])}; }

// Columns x, y, z of the triangle frame (see pose.hpp), as a matrix row by row.
IMat3 frame(const IVec3& p0, const IVec3& p1, const IVec3& p2) {
  const IVec3 x = normalized(sub(p1, p0));
  const IVec3 z = normalized(cross(x, sub(p2, p0)));
  const IVec3 y = cross(z, x);
  IMat3 f;
  for (int i = 0; i < 3; ++i) f[i] = {x[i], y[i], z[i]};
  return f;
}

IMat3 multiply(const IMat3& a, const IMat3& b) {
  IMat3 c;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) c[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return c;
}
IMat3 transpose(const IMat3& a) {
  IMat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t[i][j] = a[j][i];
  return t;
}
IVec3 times(const IMat3& a, const IVec3& v) { return {dot(a[0], v), dot(a[1], v), dot(a[2], v)}; }

// Rz(yaw) Ry(pitch) Rx(roll), rigorous.
IMat3 rotation_rpy(const Eigen::Vector3d& rpy_deg) {
  const Interval r = deg_to_rad(decimal(rpy_deg[0])), p = deg_to_rad(decimal(rpy_deg[1])),
                 y = deg_to_rad(decimal(rpy_deg[2]));
  const Interval cr = cos(r), sr = sin(r), cp = cos(p), sp = sin(p), cy = cos(y), sy = sin(y);
  IMat3 R;
  R[0] = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr};
  R[1] = {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr};
  R[2] = {-sp, cp * sr, cp * cr};
  return R;
}

Interval det(const IVec3& a, const IVec3& b, const IVec3& c) { return dot(a, cross(b, c)); }

// The sensor position from |C - B_k| = r_k, in the beacon frame (origin B1,
// e1 towards B2, e3 normal): x, y from differences of squares, z from
// r1^2 - x^2 - y^2 with the sign opposite to det[u_m0, u_m1, u_m2] (the
// tetrahedron keeps its orientation under a rotation). Intersected with
// *from_rotation; empty when the box holds no real sensor position.
IVec3 trilaterate(const std::array<IVec3, 3>& beacons, const std::array<IVec3, 3>& u,
                  const IVec3& r, const IVec3& from_rotation) {
  const IVec3 b1 = beacons[0];
  const IVec3 v2 = sub(beacons[1], b1), v3 = sub(beacons[2], b1);
  const Interval d12sq = dot(v2, v2), d12 = sqrt(d12sq);
  const IVec3 e1 = normalized(v2);
  const IVec3 e3 = normalized(cross(e1, v3));
  const IVec3 e2 = cross(e3, e1);
  const Interval p = dot(v3, e1), q = dot(v3, e2);
  const Interval r1sq = sqr(r[0]);
  const Interval x = (r1sq - sqr(r[1]) + d12sq) / (Interval(2.0) * d12);
  // y = (r1^2 - r3^2 + |v3|^2 - 2 p x) / (2q) with x substituted, so that each
  // r_k appears once: the interval evaluation is then the exact range.
  const Interval ratio = p / d12;
  const Interval y = (r1sq * (Interval(1.0) - ratio) + sqr(r[1]) * ratio - sqr(r[2]) + dot(v3, v3) -
                      ratio * d12sq) /
                     (Interval(2.0) * q);
  const Interval z2 = r1sq - sqr(x) - sqr(y);
  if (z2.hi() < 0.0) return {Interval::empty(), Interval::empty(), Interval::empty()};
  const Interval zabs = sqrt(z2);
  const Interval orientation = det(u[0], u[1], u[2]);
  Interval z = hull(zabs, -zabs);
  if (orientation.lo() > 0.0) z = -zabs;
  if (orientation.hi() < 0.0) z = zabs;
  IVec3 c;
  for (int i = 0; i < 3; ++i) {
    c[i] = intersect(b1[i] + x * e1[i] + y * e2[i] + z * e3[i], from_rotation[i]);
  }
  return c;
}

Interval to_deg(const Interval& rad) { return rad * (Interval(180.0) / pi()); }

}  // namespace

PoseEnclosure enclose_pose(const std::array<Eigen::Vector3d, 3>& beacons,
                           const std::array<DirectionBox, 3>& directions, const Association& m,
                           const IVec3& r, const Mounting& mounting,
                           const BeaconUncertainty& uncertainty) {
  // A beacon's box: each coordinate within beacon_error of the decimal written.
  std::array<IVec3, 3> b;
  for (int k = 0; k < 3; ++k) {
    b[k] = point(beacons[k]);
    if (uncertainty.beacon_error[k] != 0.0) {
      for (auto& x : b[k]) x += decimal_bound(uncertainty.beacon_error[k]);
    }
  }
  // The direction to beacon k: within target_angle of the measured one, so each component of the
  // unit vector within 2 sin(t / 2) <= t of it.
  std::array<IVec3, 3> u, p;
  for (int k = 0; k < 3; ++k) {
    u[k] = unit_vector(directions[m[k]]);
    if (uncertainty.target_error != 0.0) {
      const double t = target_angle(uncertainty.target_error, r[k]);
      for (auto& x : u[k]) x = intersect(x + Interval(-t, t), Interval(-1.0, 1.0));
    }
    p[k] = scale(r[k], u[k]);
  }
  const IMat3 world_R_beacons = frame(b[0], b[1], b[2]);
  const IMat3 sensor_R_beacons = frame(p[0], p[1], p[2]);
  const IMat3 world_R_sensor = multiply(world_R_beacons, transpose(sensor_R_beacons));
  const IVec3 sensor_position = trilaterate(b, u, r, sub(b[0], times(world_R_sensor, p[0])));
  // sensor_T_vehicle = (vehicle_T_sensor)^-1: R_sv = R_vs^T, t_sv = -R_vs^T t_vs.
  const IMat3 sensor_R_vehicle = transpose(rotation_rpy(mounting.rpy_deg));
  const IVec3 t_sv = times(sensor_R_vehicle, point(-mounting.translation));
  PoseEnclosure e;
  e.rotation = multiply(world_R_sensor, sensor_R_vehicle);
  const IVec3 offset = times(world_R_sensor, t_sv);
  for (int i = 0; i < 3; ++i) e.position[i] = sensor_position[i] + offset[i];
  const Interval unit(-1.0, 1.0);
  for (auto& row : e.rotation)
    for (auto& v : row) v = intersect(v, unit);
  const IMat3& R = e.rotation;
  e.rpy_deg = {to_deg(atan2(R[2][1], R[2][2])), to_deg(asin(-R[2][0])),
               to_deg(atan2(R[1][0], R[0][0]))};
  return e;
}

PoseEnclosure hull(const PoseEnclosure& a, const PoseEnclosure& b) {
  PoseEnclosure h;
  for (int i = 0; i < 3; ++i) {
    h.position[i] = hull(a.position[i], b.position[i]);
    h.rpy_deg[i] = hull(a.rpy_deg[i], b.rpy_deg[i]);
    for (int j = 0; j < 3; ++j) h.rotation[i][j] = hull(a.rotation[i][j], b.rotation[i][j]);
  }
  return h;
}

}  // namespace setloc
