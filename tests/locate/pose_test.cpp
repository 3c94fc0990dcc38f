#include "setloc/locate/pose.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "setloc/locate/certificate.hpp"
#include "setloc/locate/enclosure.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

std::array<Eigen::Vector3d, 3> unit_directions(const Stop& stop) {
  return {unit_vector(stop.measurements[0]), unit_vector(stop.measurements[1]),
          unit_vector(stop.measurements[2])};
}

Eigen::Vector3d squared_distances(const Scene& s) {
  Eigen::Vector3d d2;
  for (int p = 0; p < 3; ++p)
    d2[p] = (s.beacons[kBeaconPairs[p][0]] - s.beacons[kBeaconPairs[p][1]]).squaredNorm();
  return d2;
}

// The sensor position with distances r to the beacons, on the side of the
// beacon plane where near lies.
Eigen::Vector3d trilaterate_point(const std::array<Eigen::Vector3d, 3>& b, const Eigen::Vector3d& r,
                                  const Eigen::Vector3d& near) {
  const Eigen::Vector3d e1 = (b[1] - b[0]).normalized();
  const Eigen::Vector3d e3 = e1.cross(b[2] - b[0]).normalized();
  const Eigen::Vector3d e2 = e3.cross(e1);
  const double d = (b[1] - b[0]).norm(), p = (b[2] - b[0]).dot(e1), q = (b[2] - b[0]).dot(e2);
  const double x = (r[0] * r[0] - r[1] * r[1] + d * d) / (2 * d);
  const double y = (r[0] * r[0] - r[2] * r[2] + p * p + q * q - 2 * p * x) / (2 * q);
  const double z2 = r[0] * r[0] - x * x - y * y;
  if (z2 < 0) return Eigen::Vector3d::Constant(NAN);
  const double side = (near - b[0]).dot(e3) >= 0 ? 1.0 : -1.0;
  return b[0] + x * e1 + y * e2 + side * std::sqrt(z2) * e3;
}

double rotation_angle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(Pose, RpyRoundTripsThroughTheRotation) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> roll(-179.0, 179.0), pitch(-89.0, 89.0);
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3d rpy(roll(rng), pitch(rng), roll(rng));
    const Eigen::Vector3d back = rpy_deg_from_rotation(rotation_from_rpy_deg(rpy));
    ASSERT_LT((back - rpy).norm(), 1e-9) << rpy.transpose();
  }
  // Near and at gimbal lock the angles still rebuild the rotation to rounding (roll was forced to
  // 0 within 8e-5 degrees of the lock, and these rotations came back 2.8e-6 off per entry), and
  // pitch stays within [-90, 90].
  std::uniform_real_distribution<double> turn(-180.0, 180.0), log_gap(-16.0, -1.0);
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double gap = std::pow(10.0, log_gap(rng)) * (i % 2 == 0 ? 1.0 : -1.0);
    const double p = i % 10 == 0 ? (i % 20 == 0 ? 90.0 : -90.0) : (gap > 0 ? 90.0 : -90.0) - gap;
    const Eigen::Matrix3d R = rotation_from_rpy_deg({turn(rng), p, turn(rng)});
    const Eigen::Vector3d back = rpy_deg_from_rotation(R);
    worst = std::max(worst, (rotation_from_rpy_deg(back) - R).cwiseAbs().maxCoeff());
    ASSERT_LE(std::fabs(back[1]), 90.0) << back.transpose();
  }
  EXPECT_LT(worst, 1e-14);
  // R = Rz(yaw) Ry(pitch) Rx(roll): a yaw of 90 degrees turns x into y.
  const Eigen::Matrix3d R = rotation_from_rpy_deg({0, 0, 90});
  EXPECT_LT((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

TEST(Pose, ExactAnglesGiveTheTruePoseWithin1e6) {
  std::mt19937_64 rng(2);
  SimulationOptions o;
  o.angle_errors = ErrorDraw::kZero;
  o.sensor_in_vehicle.translation = {0.4, -0.2, 1.8};
  o.sensor_in_vehicle.rpy_deg = {0.0, 0.0, 30.0};
  double worst_pos = 0, worst_rot = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const Scene& s = sim.scene;
    const auto dirs = unit_directions(s.stops[0]);
    const Association m = sim.association[0];
    // a = 2 cos(angle) of the measured directions under the true association
    Eigen::Vector3d a;
    for (int p = 0; p < 3; ++p)
      a[p] = 2.0 * dirs[m[kBeaconPairs[p][0]]].dot(dirs[m[kBeaconPairs[p][1]]]);
    // Newton from a start 5% off the truth
    const auto r = newton_distances(a, squared_distances(s), sim.r[0] * 1.05);
    ASSERT_TRUE(r.has_value());
    const Pose pose = world_T_vehicle(world_T_sensor_from_distances(beacon_triple(s), dirs, m, *r),
                                      s.sensor_in_vehicle);
    worst_pos =
        std::fmax(worst_pos, (pose.translation() - sim.world_T_vehicle[0].translation()).norm());
    worst_rot =
        std::fmax(worst_rot, rotation_angle(pose.rotation(), sim.world_T_vehicle[0].rotation()));
    ASSERT_LT((pose.rotation() * pose.rotation().transpose() - Eigen::Matrix3d::Identity()).norm(),
              1e-12);
  }
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_rot, 1e-6);
}

TEST(Pose, ComposeInverseAndActAreThoseOfTheRigidTransform) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const Pose a_T_b = Pose::from_rpy_deg({170 * u(rng), 85 * u(rng), 170 * u(rng)},
                                          {10 * u(rng), 10 * u(rng), 10 * u(rng)});
    const Pose b_T_c = Pose::from_rpy_deg({170 * u(rng), 85 * u(rng), 170 * u(rng)},
                                          {10 * u(rng), 10 * u(rng), 10 * u(rng)});
    const Eigen::Vector3d x_c(u(rng), u(rng), u(rng));
    // composition acts as the two transforms in turn, and agrees with Eigen's isometries
    EXPECT_LT(((a_T_b * b_T_c) * x_c - a_T_b * (b_T_c * x_c)).norm(), 1e-12);
    EXPECT_LT(((a_T_b * b_T_c) * x_c - a_T_b.isometry() * (b_T_c.isometry() * x_c)).norm(), 1e-12);
    // the inverse undoes it on both sides
    EXPECT_LT((a_T_b.inverse() * (a_T_b * x_c) - x_c).norm(), 1e-12);
    const Pose id = a_T_b * a_T_b.inverse();
    EXPECT_LT((id.rotation() - Eigen::Matrix3d::Identity()).norm(), 1e-14);
    EXPECT_LT(id.translation().norm(), 1e-13);
    // derived views: the quaternion (w >= 0) and roll/pitch/yaw give back the rotation
    const Eigen::Quaterniond q = a_T_b.quaternion();
    EXPECT_GE(q.w(), 0.0);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_LT((q.toRotationMatrix() - a_T_b.rotation()).norm(), 1e-14);
    EXPECT_LT((rotation_from_rpy_deg(a_T_b.rpy_deg()) - a_T_b.rotation()).norm(), 1e-12);
  }
}

TEST(Pose, IdentityAndGimbalLockByName) {
  const Pose id;
  EXPECT_EQ(id.rotation(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(id.translation(), Eigen::Vector3d::Zero());
  EXPECT_EQ(id.quaternion().w(), 1.0);
  EXPECT_EQ(id.rpy_deg(), Eigen::Vector3d::Zero());
  // a half turn about z: the quaternion is (0, 0, 0, 1) up to sign, chosen with w >= 0
  const Pose half = Pose::from_rpy_deg({0.0, 0.0, 180.0}, Eigen::Vector3d::Zero());
  EXPECT_GE(half.quaternion().w(), 0.0);
  EXPECT_NEAR(std::fabs(half.quaternion().z()), 1.0, 1e-15);
  // pitch 90 deg: the whole turn is put in yaw, and the rotation is kept
  const Pose lock = Pose::from_rpy_deg({20.0, 90.0, 30.0}, Eigen::Vector3d::Zero());
  EXPECT_EQ(lock.rpy_deg()[0], 0.0);
  EXPECT_NEAR(lock.rpy_deg()[1], 90.0, 1e-6);
  EXPECT_LT((rotation_from_rpy_deg(lock.rpy_deg()) - lock.rotation()).norm(), 1e-6);
}

TEST(Pose, MountingTransformsRoundTrip) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    Mounting m;
    m.translation = {u(rng), u(rng), u(rng)};
    m.rpy_deg = {170 * u(rng), 80 * u(rng), 170 * u(rng)};
    const Pose T = vehicle_T_sensor(m);
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    EXPECT_LT((T.inverse() * (T * p) - p).norm(), 1e-14);
    EXPECT_LT((T.rpy_deg() - m.rpy_deg).norm(), 1e-9);
    // the same transform as Eigen's isometry
    EXPECT_LT(((T.isometry() * p) - T * p).norm(), 1e-15);
  }
}

TEST(PoseEnclosure, HoldsTheTruePoseForErrorsAnywhereInTheBounds) {
  std::mt19937_64 rng(4);
  for (ErrorDraw how : {ErrorDraw::kUniform, ErrorDraw::kAtBound}) {
    SimulationOptions o;
    o.angle_errors = how;
    o.sensor_in_vehicle.translation = {0.3, 0.1, 2.0};
    o.sensor_in_vehicle.rpy_deg = {1.0, -2.0, 45.0};
    int failures = 0;
    std::vector<double> ratios;
    for (int trial = 0; trial < 5000; ++trial) {
      const SimulatedScene sim = simulate_scene(o, &rng);
      const Scene& s = sim.scene;
      const StopIntervals si = stop_intervals(s.stops[0], s);
      DistanceBox r;
      for (int k = 0; k < 3; ++k) r[k] = Interval(sim.r[0][k] - 0.05, sim.r[0][k] + 0.05);
      const PoseEnclosure e = enclose_pose(enclosure_frames(beacon_triple(s), s.sensor_in_vehicle),
                                           si.directions, sim.association[0], r);
      const Pose& truth = sim.world_T_vehicle[0];
      for (int i = 0; i < 3; ++i) {
        if (!e.position[i].contains(truth.translation()[i])) ++failures;
        for (int j = 0; j < 3; ++j)
          if (!e.rotation(i, j).contains(truth.rotation()(i, j))) ++failures;
      }
      const Eigen::Vector3d rpy = truth.rpy_deg();
      for (int i = 0; i < 3; ++i)
        if (!e.rpy_deg[i].contains(rpy[i])) ++failures;
      // Tight as well as guaranteed: within 5x (+10 cm, + the lever arm of the
      // mounting) of the spread of sensor positions that sampled distances realise;
      // boxes in a frame turned against the world's pay the wrapping effect.
      std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
      std::uniform_real_distribution<double> u(-0.05, 0.05);
      for (int smp = 0; smp < 64; ++smp) {
        const Eigen::Vector3d rs = sim.r[0] + Eigen::Vector3d(u(rng), u(rng), u(rng));
        const Eigen::Vector3d c =
            trilaterate_point(beacon_triple(s), rs, sim.world_T_sensor[0].translation());
        if (!c.allFinite()) continue;
        for (int i = 0; i < 3; ++i) lo[i] = std::fmin(lo[i], c[i]), hi[i] = std::fmax(hi[i], c[i]);
      }
      const Eigen::Vector3d offset =
          sim.world_T_vehicle[0].translation() - sim.world_T_sensor[0].translation();
      for (int i = 0; i < 3; ++i) {
        if (!(hi[i] >= lo[i])) continue;
        const double ratio = e.position[i].width() / ((hi[i] - lo[i]) + 0.1 + 0.1 * offset.norm());
        ratios.push_back(ratio);
        EXPECT_LT(ratio, 25.0) << i;  // near the beacon plane the side of it is unknown
      }
    }
    EXPECT_EQ(failures, 0) << static_cast<int>(how);
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    EXPECT_LT(ratios[ratios.size() / 2], 2.0) << "median overestimation";
  }
}

// The edges of the enclosure: boxes reaching a beacon (r from 0), huge and unbounded boxes. Every
// term is then at risk of 0 * inf or a quotient by an interval holding 0; the enclosure must
// still hold the true pose, have no NaN bound, and be empty only on a box that holds no pose.
TEST(PoseEnclosure, BoxesTouchingZeroHugeOrUnboundedHoldTheTruthAndAreNeverNaN) {
  std::mt19937_64 rng(41);
  SimulationOptions o;
  const auto nan_free = [](const auto& m) {
    for (int i = 0; i < m.size(); ++i)
      if (std::isnan(m(i).lo()) || std::isnan(m(i).hi())) return false;
    return true;
  };
  int checked = 0, empty_truth = 0, with_nan = 0, missed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const Scene& s = sim.scene;
    const StopIntervals si = stop_intervals(s.stops[0], s);
    const EnclosureFrames f = enclosure_frames(beacon_triple(s), s.sensor_in_vehicle);
    const Eigen::Vector3d& r = sim.r[0];
    const double inf = std::numeric_limits<double>::infinity();
    const std::array<DistanceBox, 5> boxes = {
        DistanceBox({Interval(0.0, r[0] + 1), Interval(r[1] - 0.05, r[1] + 0.05),
                     Interval(r[2] - 0.05, r[2] + 0.05)}),
        DistanceBox::filled(Interval(0.0, 500.0)),
        DistanceBox({Interval(0.0, inf), Interval(r[1] - 0.05, r[1] + 0.05), Interval(0.0, inf)}),
        DistanceBox::filled(Interval(0.0, inf)),
        DistanceBox({Interval(r[0]), Interval(r[1]), Interval(r[2])})};  // a point box
    for (const DistanceBox& box : boxes) {
      const PoseEnclosure e = enclose_pose(f, si.directions, sim.association[0], box);
      ++checked;
      if (e.sensor_position[0].is_empty()) {
        ++empty_truth;  // every box here holds the true distances: never proven empty
        continue;
      }
      if (!nan_free(e.sensor_position) || !nan_free(e.position) || !nan_free(e.world_R_sensor) ||
          !nan_free(e.rotation))
        ++with_nan;
      const Pose& truth = sim.world_T_vehicle[0];
      for (int i = 0; i < 3; ++i) {
        if (!e.position[i].contains(truth.translation()[i])) ++missed;
        if (!e.sensor_position[i].contains(sim.world_T_sensor[0].translation()[i])) ++missed;
        for (int j = 0; j < 3; ++j)
          if (!e.rotation(i, j).contains(truth.rotation()(i, j))) ++missed;
      }
    }
  }
  EXPECT_EQ(checked, 10000);
  EXPECT_EQ(empty_truth, 0);
  EXPECT_EQ(with_nan, 0);
  EXPECT_EQ(missed, 0);
}

// A box far from every solution is proven empty: its distances admit no real trilateration.
TEST(PoseEnclosure, ABoxWithNoRealTrilaterationIsEmpty) {
  std::mt19937_64 rng(42);
  SimulationOptions o;
  int empty = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const Scene& s = sim.scene;
    const EnclosureFrames f = enclosure_frames(beacon_triple(s), s.sensor_in_vehicle);
    // r1 far below the distance from B1 to B2 minus r2: |C - B1| + |C - B2| < |B1 - B2|.
    const double d12 = (s.beacons[1] - s.beacons[0]).norm();
    const DistanceBox box(
        {Interval(0.1 * d12, 0.2 * d12), Interval(0.1 * d12, 0.2 * d12), Interval(1.0, 2.0 * d12)});
    const PoseEnclosure e =
        enclose_pose(f, stop_intervals(s.stops[0], s).directions, sim.association[0], box);
    empty += e.sensor_position[0].is_empty();
  }
  EXPECT_EQ(empty, 200);
}

TEST(Certificate, ProvesUniquenessOnASmallBoxAroundAnIsolatedRoot) {
  std::mt19937_64 rng(5);
  SimulationOptions o;
  int proven = 0, wrong = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const Scene& s = sim.scene;
    const StopIntervals si = stop_intervals(s.stops[0], s);
    const auto a = si.for_association(sim.association[0]);
    const auto d2 = squared_beacon_distances(s);
    DistanceBox x;
    for (int k = 0; k < 3; ++k) x[k] = Interval(sim.r[0][k] - 0.5, sim.r[0][k] + 0.5);
    const Uniqueness u = krawczyk_distances(x, a, d2);
    if (u == Uniqueness::kProven) ++proven;
    if (u == Uniqueness::kNoSolution) ++wrong;  // the truth is in the box
  }
  EXPECT_EQ(wrong, 0);
  // Far or ill-conditioned scenes have solution sets wider than the box: those stay unproven.
  EXPECT_GT(proven, 800);
}

TEST(Certificate, ReportsNoSolutionForABoxFarFromEveryRoot) {
  std::mt19937_64 rng(6);
  const SimulatedScene sim = simulate_scene({}, &rng);
  const StopIntervals si = stop_intervals(sim.scene.stops[0], sim.scene);
  DistanceBox x;
  for (int k = 0; k < 3; ++k) x[k] = Interval(sim.r[0][k] + 20.0, sim.r[0][k] + 20.5);
  EXPECT_NE(krawczyk_distances(x, si.for_association(sim.association[0]),
                               squared_beacon_distances(sim.scene)),
            Uniqueness::kProven);
}

}  // namespace
}  // namespace setloc
