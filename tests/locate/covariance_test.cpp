#include "setloc/locate/covariance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Dense>

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/locate/pose.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kArcsec = kDeg / 3600.0;
using Z = Eigen::Matrix<double, 15, 1>;

// The pose as the engine computes it from z (six angles in radians, nine beacon
// coordinates): directions, a = 2 cos between, Newton from r0, the rigid motion.
struct Chain {
  Stop stop;
  std::array<Eigen::Vector3d, 3> beacons;
  Association m;
  Mounting mounting;

  std::optional<Pose> operator()(const Z& dz, const Eigen::Vector3d& r0) const {
    Stop s = stop;
    for (int n = 0; n < 3; ++n) {
      s.measurements[n].azimuth_deg += dz[n] / kDeg;
      s.measurements[n].elevation_deg += dz[3 + n] / kDeg;
    }
    std::array<Eigen::Vector3d, 3> b = beacons, u;
    for (int k = 0; k < 3; ++k) b[k] += dz.segment<3>(6 + 3 * k);
    for (int n = 0; n < 3; ++n) u[n] = unit_vector(s.measurements[n]);
    Eigen::Vector3d a, d2;
    for (int p = 0; p < 3; ++p) {
      const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
      a[p] = 2.0 * u[m[i]].dot(u[m[j]]);
      d2[p] = (b[i] - b[j]).squaredNorm();
    }
    const auto r = newton_distances(a, d2, r0);
    if (!r) return std::nullopt;
    return world_T_vehicle(world_T_sensor_from_distances(b, u, m, *r), mounting);
  }
};

// (dt, dtheta) of `p` from `ref`, dtheta the rotation vector of R_p R_ref^T.
Eigen::Matrix<double, 6, 1> pose_error(const Pose& p, const Pose& ref) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = p.translation() - ref.translation();
  const Eigen::AngleAxisd aa(p.rotation() * ref.rotation().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

SimulationOptions scene_options(int seed) {
  SimulationOptions o;
  o.sensor_in_vehicle.translation = {0.4, -0.2, 1.6};
  o.sensor_in_vehicle.rpy_deg = {0.5, -1.0, 10.0 * (seed % 5)};
  return o;
}

// Distances that solve the measured angles, from the true ones.
Eigen::Vector3d root(const Chain& chain, const Eigen::Vector3d& r_true) {
  std::array<Eigen::Vector3d, 3> u;
  for (int n = 0; n < 3; ++n) u[n] = unit_vector(chain.stop.measurements[n]);
  Eigen::Vector3d a, d2;
  for (int p = 0; p < 3; ++p) {
    const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
    a[p] = 2.0 * u[chain.m[i]].dot(u[chain.m[j]]);
    d2[p] = (chain.beacons[i] - chain.beacons[j]).squaredNorm();
  }
  return newton_distances(a, d2, r_true).value();
}

// The sample covariance of pose errors, and how far its diagonal is from a linearisation's.
struct SampleCovariance {
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  PoseMatrix6 sum2 = PoseMatrix6::Zero();
  int n = 0;

  void add(const Pose& p, const Pose& truth) {
    const auto e = pose_error(p, truth);
    sum += e;
    sum2 += e * e.transpose();
    ++n;
  }
  // Expects each diagonal term within `tolerance` of C's (relative); returns the worst.
  double worst_diagonal(const PoseMatrix6& C, double tolerance, int seed) const {
    const Eigen::Matrix<double, 6, 1> mean = sum / n;
    const PoseMatrix6 sample = (sum2 - n * mean * mean.transpose()) / (n - 1);
    double worst = 0.0;
    for (int d = 0; d < 6; ++d) {
      const double ratio = sample(d, d) / C(d, d);
      worst = std::max(worst, std::fabs(ratio - 1.0));
      EXPECT_NEAR(ratio, 1.0, tolerance) << "seed " << seed << ", term " << d;
    }
    return worst;
  }
};

TEST(PoseCovariance, JacobianMatchesCentralDifferencesOnSeededScenes) {
  double worst = 0.0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(1000 + seed);
    const SimulatedScene sim = simulate_scene(scene_options(seed), &rng);
    const Chain chain{sim.scene.stops[0], beacon_triple(sim.scene), sim.association[0],
                      sim.scene.sensor_in_vehicle};
    const Eigen::Vector3d r = root(chain, sim.r[0]);
    const auto J = pose_jacobian(chain.beacons, chain.stop, chain.m, r, chain.mounting);
    ASSERT_TRUE(J) << "seed " << seed;
    const Pose p0 = *chain(Z::Zero(), r);
    for (int c = 0; c < 15; ++c) {
      // Steps where truncation (h^2) and Newton's rounding (1e-15 r / h) are both far below 1e-6.
      const double h = c < 6 ? 1e-5 : 1e-4;
      Z dz = Z::Zero();
      dz[c] = h;
      const auto plus = chain(dz, r);
      const auto minus = chain(-dz, r);
      ASSERT_TRUE(plus && minus);
      const Eigen::Matrix<double, 6, 1> fd =
          (pose_error(*plus, p0) - pose_error(*minus, p0)) / (2.0 * h);
      const double rel = (J->col(c) - fd).norm() / J->col(c).norm();
      worst = std::max(worst, rel);
      EXPECT_LE(rel, 1e-6) << "seed " << seed << ", column " << c;
    }
  }
  std::printf("Jacobian vs central differences: worst column relative error %.2e\n", worst);
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(PoseCovariance, DiagonalMatchesTheSampleCovarianceOfPerturbedMeasurements) {
  const int samples = std::max(10000, testing::scaled(10000));
  double worst = 0.0;
  for (int seed = 0; seed < 20; ++seed) {
    std::mt19937_64 rng(2000 + seed);
    SimulationOptions o = scene_options(seed);
    o.angle_errors = ErrorDraw::kZero;  // linearise at the truth
    const SimulatedScene sim = simulate_scene(o, &rng);
    const Chain chain{sim.scene.stops[0], beacon_triple(sim.scene), sim.association[0],
                      sim.scene.sensor_in_vehicle};
    // Odd seeds add beacon errors (sigma 5 mm, Gaussian) to the angles' uniform errors.
    CovarianceOptions options;
    options.beacon_sigma = seed % 2 == 1 ? 0.005 : 0.0;
    const auto C = pose_covariance(sim.scene, 0, chain.m, sim.r[0], options);
    ASSERT_TRUE(C) << "seed " << seed;
    EXPECT_EQ(C->from, CovarianceSource::kBoundOverSqrt3);

    const double az = sim.scene.azimuth_error_arcsec * kArcsec;
    const double el = sim.scene.elevation_error_arcsec * kArcsec;
    std::uniform_real_distribution<double> u_az(-az, az), u_el(-el, el);
    std::normal_distribution<double> n_b(0.0, options.beacon_sigma);
    SampleCovariance sample;
    for (int i = 0; i < samples; ++i) {
      Z dz;
      for (int k = 0; k < 3; ++k) dz[k] = u_az(rng);
      for (int k = 3; k < 6; ++k) dz[k] = u_el(rng);
      for (int k = 6; k < 15; ++k) dz[k] = options.beacon_sigma > 0 ? n_b(rng) : 0.0;
      const auto p = chain(dz, sim.r[0]);
      if (!p) continue;
      sample.add(*p, sim.world_T_vehicle[0]);
    }
    ASSERT_GE(sample.n, samples - samples / 1000) << "seed " << seed;
    worst = std::max(worst, sample.worst_diagonal(C->matrix, 0.10, seed));
  }
  std::printf("covariance vs sample covariance (%d poses each): worst |ratio - 1| %.3f\n", samples,
              worst);
  ::testing::Test::RecordProperty("worst_diagonal_deviation", std::to_string(worst));
}

// With target_error the directions go to points within e of the beacons: the covariance holds
// their spread (it held only the angles' before: a hunt's scene at e = 5 cm and 1" had position
// sigmas 210 to 260 times too small).
// Each sample sights points uniform in the ball of radius e about the beacons from the true pose;
// e = 5 mm keeps the samples where the linearisation holds (at 5 cm one scene's weakest axis has
// a standard deviation of 1.1 m, and there the spread is 1.5 times the linear one).
TEST(PoseCovariance, TargetErrorsAreInTheCovariance) {
  const int samples = std::max(4000, testing::scaled(4000));
  double worst = 0.0;
  for (int seed = 0; seed < 10; ++seed) {
    std::mt19937_64 rng(3000 + seed);
    SimulationOptions o = scene_options(seed);
    o.angle_errors = ErrorDraw::kZero;
    o.azimuth_error_arcsec = o.elevation_error_arcsec = 1.0;
    SimulatedScene sim = simulate_scene(o, &rng);
    sim.scene.target_error = 0.005;
    const Chain chain{sim.scene.stops[0], beacon_triple(sim.scene), sim.association[0],
                      sim.scene.sensor_in_vehicle};
    const auto C = pose_covariance(sim.scene, 0, chain.m, sim.r[0]);
    ASSERT_TRUE(C) << "seed " << seed;
    const Pose& truth = sim.world_T_sensor[0];
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    SampleCovariance sample;
    for (int i = 0; i < samples; ++i) {
      Chain sighted = chain;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d delta;
        do delta = {u(rng), u(rng), u(rng)};
        while (delta.squaredNorm() > 1.0);
        const Eigen::Vector3d d =
            truth.rotation().transpose() *
            (chain.beacons[k] + sim.scene.target_error * delta - truth.translation());
        Direction& meas = sighted.stop.measurements[chain.m[k]];
        meas.azimuth_deg = std::atan2(d.y(), d.x()) / kDeg;
        meas.elevation_deg = std::atan2(d.z(), d.head<2>().norm()) / kDeg;
      }
      const auto p = sighted(Z::Zero(), sim.r[0]);
      if (!p) continue;
      sample.add(*p, sim.world_T_vehicle[0]);
    }
    ASSERT_GE(sample.n, samples - samples / 100) << "seed " << seed;
    worst = std::max(worst, sample.worst_diagonal(C->matrix, 0.10, seed));
  }
  std::printf("target_error covariance vs sample (%d poses each): worst |ratio - 1| %.3f\n",
              samples, worst);
}

TEST(PoseCovariance, GivenSigmasAreUsedAndSaidSo) {
  std::mt19937_64 rng(7);
  const SimulatedScene sim = simulate_scene(scene_options(0), &rng);
  const Chain chain{sim.scene.stops[0], beacon_triple(sim.scene), sim.association[0],
                    sim.scene.sensor_in_vehicle};
  const Eigen::Vector3d r = root(chain, sim.r[0]);
  const auto bound = pose_covariance(sim.scene, 0, chain.m, r);
  CovarianceOptions o;
  o.angle_sigma = AngleSigmaArcsec{sim.scene.azimuth_error_arcsec / std::sqrt(3.0) * 2.0,
                                   sim.scene.elevation_error_arcsec / std::sqrt(3.0) * 2.0};
  const auto sigma = pose_covariance(sim.scene, 0, chain.m, r, o);
  ASSERT_TRUE(bound && sigma);
  EXPECT_EQ(sigma->from, CovarianceSource::kSigma);
  EXPECT_STREQ(to_string(sigma->from), "sigma");
  EXPECT_STREQ(to_string(bound->from), "bound/sqrt(3)");
  // Twice the sigma, four times the covariance.
  EXPECT_LT((sigma->matrix - 4.0 * bound->matrix).norm(), 1e-9 * sigma->matrix.norm());
  // Symmetric and positive semi-definite.
  EXPECT_EQ(bound->matrix, bound->matrix.transpose());
  const Eigen::SelfAdjointEigenSolver<PoseMatrix6> eig(bound->matrix);
  EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-12 * eig.eigenvalues().maxCoeff());
}

// The scene's own datasheet sigmas (angle_sigma, any unit) and beacon_error are what the
// covariance takes by default: 1 mgon is 3.24", and a bound e per coordinate is e / sqrt(3).
TEST(PoseCovariance, TheScenesSigmasAndBeaconErrorsAreTakenByDefault) {
  std::mt19937_64 rng(9);
  SimulatedScene sim = simulate_scene(scene_options(0), &rng);
  const Chain chain{sim.scene.stops[0], beacon_triple(sim.scene), sim.association[0],
                    sim.scene.sensor_in_vehicle};
  const Eigen::Vector3d r = root(chain, sim.r[0]);
  CovarianceOptions given;
  given.angle_sigma = AngleSigmaArcsec{2.0 * 3.24, 3.24};
  given.beacon_sigma = 0.003 / std::sqrt(3.0);
  const auto expected = pose_covariance(sim.scene, 0, chain.m, r, given);
  sim.scene.angle_sigma = AngleSigma{2.0, 1.0, SigmaUnit::kMgon};
  sim.scene.beacon_error = {0.003, 0.003, 0.003};
  const auto from_scene = pose_covariance(sim.scene, 0, chain.m, r);
  ASSERT_TRUE(expected && from_scene);
  EXPECT_EQ(from_scene->from, CovarianceSource::kSigma);
  EXPECT_LT((from_scene->matrix - expected->matrix).norm(), 1e-9 * expected->matrix.norm());
  // Without sigmas the bounds divided by sqrt(3) are used, and said so.
  sim.scene.angle_sigma.reset();
  EXPECT_EQ(pose_covariance(sim.scene, 0, chain.m, r)->from, CovarianceSource::kBoundOverSqrt3);
}

TEST(PoseCovariance, NegativeOrNonFiniteSigmasAreRejected) {
  std::mt19937_64 rng(8);
  const SimulatedScene sim = simulate_scene(scene_options(0), &rng);
  CovarianceOptions o;
  o.angle_sigma = AngleSigmaArcsec{-1.0, 1.0};
  EXPECT_THROW(pose_covariance(sim.scene, 0, sim.association[0], sim.r[0], o), InvalidInput);
  o.angle_sigma.reset();
  o.beacon_sigma = NAN;
  EXPECT_THROW(pose_covariance(sim.scene, 0, sim.association[0], sim.r[0], o), InvalidInput);
  LocateOptions lo;
  lo.covariance = o;
  EXPECT_NE(lo.invalid_reason().find("covariance.beacon_sigma"), std::string::npos);
}

TEST(PoseCovariance, LocateGivesEveryConvergedCandidateAPoseWithCovariance) {
  std::mt19937_64 rng(9);
  SimulationOptions o = scene_options(1);
  o.stops = 4;
  const SimulatedScene sim = simulate_scene(o, &rng);
  const LocateResult result = locate(sim.scene);
  for (const StopResult& s : result.stops) {
    for (const Candidate& c : s.candidates) {
      if (c.newton_converged) {
        EXPECT_TRUE(c.covariance);
      }
    }
  }
  if (result.status != LocateStatus::kUnique) GTEST_SKIP() << "not unique after 4 stops";
  const auto pwc = result.pose_with_covariance();
  ASSERT_TRUE(result.unique_candidate());
  ASSERT_TRUE(pwc);
  EXPECT_EQ(pwc->world_T_vehicle.translation(), result.world_T_vehicle->translation());
  // ROS order: x, y, z, w of the quaternion with w >= 0, the 6x6 row by row.
  const Eigen::Quaterniond q = result.world_T_vehicle->quaternion();
  const auto xyzw = pwc->orientation_xyzw();
  EXPECT_EQ(xyzw[0], q.x());
  EXPECT_EQ(xyzw[3], q.w());
  EXPECT_GE(xyzw[3], 0.0);
  const auto ros = pwc->ros_covariance();
  EXPECT_EQ(ros[1], pwc->covariance.matrix(0, 1));
  EXPECT_EQ(ros[6 * 5 + 3], pwc->covariance.matrix(5, 3));
}

// Newton from a ghost candidate often finds no root of the measured angles (their central values
// are no pose near it): its pose, the hull's centre, still carries the hand-off fields, linearised
// there, since docs/cli.md puts them in every candidate's pose.
TEST(PoseCovariance, EveryCandidatePoseCarriesACovarianceConvergedOrNot) {
  std::mt19937_64 rng(31);
  int without_root = 0, poses = 0;
  for (int n = 0; n < 60; ++n) {
    SimulationOptions o = scene_options(n);
    o.stops = 3;
    o.azimuth_error_arcsec = o.elevation_error_arcsec = 300.0;
    o.angle_errors = ErrorDraw::kAtBound;
    const SimulatedScene sim = simulate_scene(o, &rng);
    LocateOptions lo;
    lo.all_stops = true;
    lo.threads = 1;
    for (const StopResult& s : locate(sim.scene, lo).stops) {
      for (const Candidate& c : s.candidates) {
        if (!c.world_T_vehicle) continue;
        ++poses;
        if (!c.newton_converged) ++without_root;
        // The distances reported are the pose's own, converged or not (they were the
        // component centre's, up to 0.38 m from the pose's, when Newton did not converge).
        const Pose world_T_sensor =
            *c.world_T_vehicle * vehicle_T_sensor(sim.scene.sensor_in_vehicle);
        for (int k = 0; k < 3; ++k) {
          EXPECT_NEAR(c.r_all[k], (sim.scene.beacons[k] - world_T_sensor.translation()).norm(),
                      1e-6 * c.r_all[k])
              << "scene " << n << ", beacon " << k << ", converged " << c.newton_converged;
        }
        ASSERT_TRUE(c.covariance) << "scene " << n;
        const PoseMatrix6& C = c.covariance->matrix;
        EXPECT_TRUE(C.allFinite());
        EXPECT_LE((C - C.transpose()).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff());
        for (int k = 0; k < 6; ++k) EXPECT_GE(C(k, k), 0.0);
      }
    }
  }
  EXPECT_GE(without_root, 5) << poses << " poses";  // candidates whose Newton did not converge
  // Nearly collinear beacons 80 m apart (an audit's scene): at stop 0 the first candidate's
  // Newton finds no root of the measured angles at all.
  Scene ghost;
  ghost.beacons = {Eigen::Vector3d(68.42523064030807, 99.54905377364928, 7.474889626239375),
                   Eigen::Vector3d(10.241027966413995, 41.84531015431334, 6.167604860583711),
                   Eigen::Vector3d(32.95125272782872, 63.29185773580392, 5.123863639801848)};
  ghost.azimuth_error_arcsec = ghost.elevation_error_arcsec = 100.0;
  Stop st;
  st.measurements = {{141.47628560320828, 13.666605642699155},
                     {68.42149754440507, 8.270751646148206},
                     {40.39749250597156, 4.5067934057613455}};
  ghost.stops = {st};
  int no_root = 0;
  const LocateResult ghosts = locate(ghost);
  for (const Candidate& c : ghosts.stops.at(0).candidates) {
    ASSERT_TRUE(c.world_T_vehicle);
    EXPECT_TRUE(c.covariance);
    Stop s0 = st;
    Eigen::Vector3d a, d2;
    for (int p = 0; p < 3; ++p) {
      const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
      a[p] = 2.0 * unit_vector(s0.measurements[c.association[i]])
                       .dot(unit_vector(s0.measurements[c.association[j]]));
      d2[p] = (ghost.beacons[i] - ghost.beacons[j]).squaredNorm();
    }
    if (!newton_distances(a, d2, c.r)) ++no_root;
  }
  EXPECT_GE(no_root, 1);
}

}  // namespace
}  // namespace setloc
