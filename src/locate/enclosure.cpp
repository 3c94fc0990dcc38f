#include "setloc/locate/enclosure.hpp"

#include "setloc/locate/target_error.hpp"

namespace setloc {
namespace {

// Columns x, y, z of the triangle frame (see pose.hpp).
IMatrix3 triangle_frame(const IVector3& p0, const IVector3& p1, const IVector3& p2) {
  const IVector3 x = normalized(p1 - p0);
  const IVector3 z = normalized(x.cross(p2 - p0));
  IMatrix3 f;
  f << x, z.cross(x), z;
  return f;
}

// Rz(yaw) Ry(pitch) Rx(roll), rigorous.
IMatrix3 rotation_rpy(const Eigen::Vector3d& rpy_deg) {
  const Interval r = deg_to_rad(decimal(rpy_deg[0])), p = deg_to_rad(decimal(rpy_deg[1])),
                 y = deg_to_rad(decimal(rpy_deg[2]));
  const Interval cr = cos(r), sr = sin(r), cp = cos(p), sp = sin(p), cy = cos(y), sy = sin(y);
  IMatrix3 R;
  R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return R;
}

// The sensor position from |C - B_k| = r_k, in the beacon frame: x, y from differences of
// squares, z from r1^2 - x^2 - y^2 with the sign opposite to det[u_m0, u_m1, u_m2] (the
// tetrahedron keeps its orientation under a rotation). Intersected with *from_rotation; empty
// only when that is proven: z^2 < 0 over the whole box, or the two enclosures disjoint.
//
// An interval that went through an indeterminate form (0 * inf, a quotient by an interval
// holding 0) comes out NaN, which the interval type does not tell from empty; such a coordinate
// is never taken for a proof: it falls back to the other enclosure, or to |C - B1| <= r1.
IVector3 trilaterate(const EnclosureFrames& f, const std::array<IVector3, 3>& u,
                     const DistanceBox& r, const IVector3& from_rotation) {
  const Interval r1sq = sqr(r[0]);
  const Interval x = (r1sq - sqr(r[1]) + f.d12sq) / (Interval(2.0) * f.d12);
  // y = (r1^2 - r3^2 + |v3|^2 - 2 p x) / (2q) with x substituted, so that each
  // r_k appears once: the interval evaluation is then the exact range.
  const Interval ratio = f.p / f.d12;
  const Interval y =
      (r1sq * (Interval(1.0) - ratio) + sqr(r[1]) * ratio - sqr(r[2]) + f.v3sq - ratio * f.d12sq) /
      (Interval(2.0) * f.q);
  const Interval z2 = r1sq - sqr(x) - sqr(y);
  if (!z2.is_empty() && z2.hi() < 0.0) return IVector3::Constant(Interval::empty());
  const Interval zabs = sqrt(z2);
  const Interval orientation = u[0].cross(u[1]).dot(u[2]);
  Interval z = hull(zabs, -zabs);
  if (orientation.lo() > 0.0) z = -zabs;
  if (orientation.hi() < 0.0) z = zabs;
  const IVector3 c = f.b1 + f.world_R_beacons * IVector3(x, y, z);
  IVector3 out;
  for (int i = 0; i < 3; ++i) {
    const bool by_distances = !c[i].is_empty(), by_rotation = !from_rotation[i].is_empty();
    if (by_distances && by_rotation) {
      out[i] = intersect(c[i], from_rotation[i]);
      if (out[i].is_empty()) return IVector3::Constant(Interval::empty());
    } else if (by_distances) {
      out[i] = c[i];
    } else if (by_rotation) {
      out[i] = from_rotation[i];
    } else {
      out[i] = f.b1[i] + Interval(-r[0].hi(), r[0].hi());
    }
  }
  return out;
}

// A rotation's entries lie in [-1, 1]: an entry that came out NaN (see trilaterate) is that.
Interval rotation_entry(const Interval& v) {
  const Interval unit(-1.0, 1.0);
  return v.is_empty() ? unit : intersect(v, unit);
}

Interval to_deg(const Interval& rad) { return rad * (Interval(180.0) / pi()); }

}  // namespace

EnclosureFrames enclosure_frames(const std::array<Eigen::Vector3d, 3>& beacons,
                                 const Mounting& mounting, const BeaconUncertainty& uncertainty) {
  // A beacon's box: each coordinate within beacon_error of the decimal written.
  std::array<IVector3, 3> b;
  for (int k = 0; k < 3; ++k) {
    b[k] = decimal_vector(beacons[k]);
    if (uncertainty.beacon_error[k] != 0.0) {
      b[k] = b[k] + IVector3::Constant(decimal_bound(uncertainty.beacon_error[k]));
    }
  }
  EnclosureFrames f;
  f.target_error = uncertainty.target_error;
  f.b1 = b[0];
  const IVector3& b2 = b[1];
  const IVector3& b3 = b[2];
  f.world_R_beacons = triangle_frame(f.b1, b2, b3);
  const IVector3 v2 = b2 - f.b1, v3 = b3 - f.b1;
  f.d12sq = squared_norm(v2);
  f.d12 = sqrt(f.d12sq);
  f.p = v3.dot(f.world_R_beacons.col(0));
  f.q = v3.dot(f.world_R_beacons.col(1));
  f.v3sq = squared_norm(v3);
  // sensor_T_vehicle = (vehicle_T_sensor)^-1: R_sv = R_vs^T, t_sv = -R_vs^T t_vs.
  f.sensor_R_vehicle = rotation_rpy(mounting.rpy_deg).transpose();
  f.sensor_t_vehicle = f.sensor_R_vehicle * decimal_vector(-mounting.translation);
  return f;
}

PoseEnclosure enclose_pose(const EnclosureFrames& f, const std::array<DirectionBox, 3>& directions,
                           const Association& m, const DistanceBox& r) {
  // The direction to beacon k: within target_angle of the measured one, so each component of the
  // unit vector within 2 sin(t / 2) <= t of it.
  std::array<IVector3, 3> u, p;
  for (int k = 0; k < 3; ++k) {
    u[k] = unit_vector(directions[m[k]]);
    if (f.target_error != 0.0) {
      const double t = target_angle(f.target_error, r[k]);
      for (Interval& x : u[k]) x = intersect(x + Interval(-t, t), Interval(-1.0, 1.0));
    }
    p[k] = r[k] * u[k];
  }
  const IMatrix3 sensor_R_beacons = triangle_frame(p[0], p[1], p[2]);
  const IMatrix3 world_R_sensor =
      (f.world_R_beacons * sensor_R_beacons.transpose()).unaryExpr(&rotation_entry);
  const IVector3 sensor_position = trilaterate(f, u, r, f.b1 - world_R_sensor * p[0]);
  PoseEnclosure e;
  e.rotation = (world_R_sensor * f.sensor_R_vehicle).unaryExpr(&rotation_entry);
  e.position = sensor_position + world_R_sensor * f.sensor_t_vehicle;
  e.sensor_position = sensor_position;
  e.world_R_sensor = world_R_sensor;
  const IMatrix3& R = e.rotation;
  e.rpy_deg = {to_deg(atan2(R(2, 1), R(2, 2))), to_deg(asin(-R(2, 0))),
               to_deg(atan2(R(1, 0), R(0, 0)))};
  return e;
}

PoseEnclosure hull(const PoseEnclosure& a, const PoseEnclosure& b) {
  const auto h = [](const Interval& x, const Interval& y) { return hull(x, y); };
  return {a.position.binaryExpr(b.position, h), a.rotation.binaryExpr(b.rotation, h),
          a.rpy_deg.binaryExpr(b.rpy_deg, h), a.sensor_position.binaryExpr(b.sensor_position, h),
          a.world_R_sensor.binaryExpr(b.world_R_sensor, h)};
}

}  // namespace setloc
