#include "setloc/p3p.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

namespace setloc {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Points = std::array<Vector3d, 3>;

// Bearings exact to rounding: the pose error is ~1e-13 (median) and stayed below 1e-6 in 2e6
// such random scenes; it grows past that only within ~1e-5 (relative) of the danger cylinder,
// where the true solution becomes a double root and λ is known to about sqrt(ε) only.
constexpr double kPoseTolerance = 1e-6;
// Residuals of |λ_i f_i - λ_j f_j|² = d_ij², relative to the largest d_ij².
constexpr double kResidualTolerance = 1e-9;

struct Scene {
  Points world;
  Matrix3d R_sensor_world;
  Vector3d t_sensor_world;
  Points bearings;
  Vector3d lambda;
};

enum class Placement { kGroundVehicle, kAnywhere };

Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// Beacons tens of metres apart (pairwise >= 10 m, in a 100 m disc, 0-10 m high); the sensor
// 1-3 m above the ground or anywhere in a 160 m cube (above, below, inside the triangle), in any
// attitude, so bearings cover the whole sphere.
Scene random_scene(std::mt19937_64& rng, Placement placement) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scene s;
  for (;;) {
    for (Vector3d& x : s.world) {
      do {
        x = Vector3d(50.0 * u(rng), 50.0 * u(rng), 5.0 + 5.0 * u(rng));
      } while (x.head<2>().norm() > 50.0);
    }
    const double d01 = (s.world[0] - s.world[1]).norm();
    const double d02 = (s.world[0] - s.world[2]).norm();
    const double d12 = (s.world[1] - s.world[2]).norm();
    const double area2 = (s.world[1] - s.world[0]).cross(s.world[2] - s.world[0]).norm();
    const double longest = std::max({d01, d02, d12});
    if (std::min({d01, d02, d12}) >= 10.0 && area2 >= 0.1 * longest * longest) break;
  }
  Vector3d centre;
  for (;;) {
    centre = placement == Placement::kGroundVehicle
                 ? Vector3d(60.0 * u(rng), 60.0 * u(rng), 2.0 + u(rng))
                 : Vector3d(80.0 * u(rng), 80.0 * u(rng), 80.0 * u(rng));
    const bool clear = std::all_of(s.world.begin(), s.world.end(),
                                   [&](const Vector3d& x) { return (x - centre).norm() > 1.0; });
    if (clear) break;
  }
  s.R_sensor_world = random_rotation(rng);
  s.t_sensor_world = -s.R_sensor_world * centre;
  for (int i = 0; i < 3; ++i) {
    const Vector3d x = s.R_sensor_world * s.world[i] + s.t_sensor_world;
    s.lambda[i] = x.norm();
    s.bearings[i] = x / s.lambda[i];
  }
  return s;
}

double rotation_error(const Matrix3d& a, const Matrix3d& b) {
  const Eigen::AngleAxisd d(a * b.transpose());
  return std::abs(d.angle());
}

Vector3d centre_of(const P3PPose& p) {
  return -p.sensor_T_world.rotation().transpose() * p.sensor_T_world.translation();
}

bool pose_matches(const P3PPose& p, const Scene& s, double tol) {
  const Vector3d true_centre = -s.R_sensor_world.transpose() * s.t_sensor_world;
  return rotation_error(p.sensor_T_world.rotation(), s.R_sensor_world) <= tol &&
         (centre_of(p) - true_centre).norm() <= tol;
}

bool contains_true_pose(const std::vector<P3PPose>& poses, const Scene& s, double tol) {
  return std::any_of(poses.begin(), poses.end(),
                     [&](const P3PPose& p) { return pose_matches(p, s, tol); });
}

double max_relative_residual(const Points& bearings, const Points& world, const Vector3d& l) {
  double longest2 = 0.0;
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double d2 = (world[i] - world[j]).squaredNorm();
      const Vector3d fi = bearings[i].normalized();
      const Vector3d fj = bearings[j].normalized();
      const double li = l[i] * bearings[i].norm();
      const double lj = l[j] * bearings[j].norm();
      const double r = li * li + lj * lj - 2.0 * li * lj * fi.dot(fj) - d2;
      longest2 = std::max(longest2, d2);
      worst = std::max(worst, std::abs(r));
    }
  }
  return worst / longest2;
}

// Every solution is finite, positive, satisfies the distance equations and maps the world
// points onto the rays; R is a rotation.
void expect_valid_solutions(const Points& bearings, const Points& world,
                            const std::vector<P3PPose>& poses) {
  EXPECT_LE(poses.size(), 4u);
  double scale = 0.0;
  for (const Vector3d& x : world) scale = std::max(scale, x.norm());
  for (const P3PPose& p : poses) {
    ASSERT_TRUE(p.sensor_T_world.rotation().allFinite() &&
                p.sensor_T_world.translation().allFinite() && p.lambda.allFinite());
    EXPECT_GT(p.lambda.minCoeff(), 0.0);
    EXPECT_LE(max_relative_residual(bearings, world, p.lambda), kResidualTolerance);
    EXPECT_LE((p.sensor_T_world.rotation().transpose() * p.sensor_T_world.rotation() -
               Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-12);
    EXPECT_NEAR(p.sensor_T_world.rotation().determinant(), 1.0, 1e-12);
    for (int i = 0; i < 3; ++i) {
      const Vector3d x = p.sensor_T_world.rotation() * world[i] + p.sensor_T_world.translation();
      EXPECT_LE((x - p.lambda[i] * bearings[i]).norm(), 1e-8 * std::max(1.0, scale));
    }
  }
}

void expect_true_pose_found(Placement placement, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<P3PPose> poses;
  std::vector<Vector3d> lambdas;
  int misses = 0;
  for (int trial = 0; trial < 10000; ++trial) {
    const Scene s = random_scene(rng, placement);
    p3p(s.bearings, s.world, &poses);
    if (!contains_true_pose(poses, s, kPoseTolerance)) {
      ++misses;
      ADD_FAILURE() << "trial " << trial << ": true pose not among " << poses.size();
    }
    expect_valid_solutions(s.bearings, s.world, poses);
    p3p_distances(s.bearings, s.world, &lambdas);
    ASSERT_EQ(lambdas.size(), poses.size());
    const bool distances_found = std::any_of(lambdas.begin(), lambdas.end(), [&](const auto& l) {
      return (l - s.lambda).cwiseAbs().maxCoeff() <= kPoseTolerance;
    });
    EXPECT_TRUE(distances_found) << "trial " << trial;
  }
  EXPECT_EQ(misses, 0);
}

TEST(P3P, TruePoseIsAmongTheSolutionsOfTenThousandGroundVehicleScenes) {
  expect_true_pose_found(Placement::kGroundVehicle, 20240601);
}

TEST(P3P, TruePoseIsAmongTheSolutionsOfTenThousandScenesWithTheSensorAnywhere) {
  expect_true_pose_found(Placement::kAnywhere, 20240602);
}

TEST(P3P, BearingsBehindAndBelowTheSensorAreSolved) {
  // A sensor looking along +z with every beacon behind it (negative z) and below its horizon.
  const Points world = {Vector3d(0, 0, 0), Vector3d(30, 0, 0), Vector3d(0, 40, 0)};
  const Matrix3d R = Matrix3d::Identity();
  const Vector3d centre(10, 10, 5);  // beacons below; seen with negative z in the sensor frame
  const Vector3d t = -R * centre;
  Points bearings;
  for (int i = 0; i < 3; ++i) bearings[i] = (R * world[i] + t).normalized();
  for (const Vector3d& f : bearings) ASSERT_LT(f.z(), 0.0);
  std::vector<P3PPose> poses;
  p3p(bearings, world, &poses);
  Scene s{world, R, t, bearings, {}};
  EXPECT_TRUE(contains_true_pose(poses, s, 1e-9));
  expect_valid_solutions(bearings, world, poses);
}

TEST(P3P, SensorBetweenTwoBeaconsWithAntipodalBearingsIsSolved) {
  const Points world = {Vector3d(-20, 0, 1), Vector3d(30, 0, 1), Vector3d(5, 25, 3)};
  std::mt19937_64 rng(7);
  const Matrix3d R = random_rotation(rng);
  const Vector3d centre(0, 0, 1);  // on the segment between beacons 0 and 1
  const Vector3d t = -R * centre;
  Points bearings;
  for (int i = 0; i < 3; ++i) bearings[i] = (R * world[i] + t).normalized();
  ASSERT_NEAR(bearings[0].dot(bearings[1]), -1.0, 1e-15);
  std::vector<P3PPose> poses;
  p3p(bearings, world, &poses);
  EXPECT_TRUE(contains_true_pose(poses, Scene{world, R, t, bearings, {}}, 1e-7));
  expect_valid_solutions(bearings, world, poses);
}

TEST(P3P, SensorInThePlaneOfTheBeaconsIsSolved) {
  std::mt19937_64 rng(11);
  const Points world = {Vector3d(0, 0, 2), Vector3d(40, 5, 2), Vector3d(10, 35, 2)};
  std::vector<P3PPose> poses;
  for (const Vector3d& centre : {Vector3d(60, 60, 2), Vector3d(15, 12, 2), Vector3d(-30, 5, 2)}) {
    const Matrix3d R = random_rotation(rng);
    const Vector3d t = -R * centre;
    Points bearings;
    for (int i = 0; i < 3; ++i) bearings[i] = (R * world[i] + t).normalized();
    p3p(bearings, world, &poses);
    EXPECT_TRUE(contains_true_pose(poses, Scene{world, R, t, bearings, {}}, 1e-7));
    expect_valid_solutions(bearings, world, poses);
  }
}

Scene scene_from(const Points& world, const Matrix3d& R, const Vector3d& centre) {
  Scene s{world, R, -R * centre, {}, {}};
  for (int i = 0; i < 3; ++i) {
    const Vector3d x = R * world[i] + s.t_sensor_world;
    s.lambda[i] = x.norm();
    s.bearings[i] = x / s.lambda[i];
  }
  return s;
}

TEST(P3P, SymmetricSceneWhereBothGeneratorConicsAreDegenerateIsSolved) {
  // Mutually orthogonal bearings to an equilateral triangle: det D1 = det D2 = 0 exactly.
  const Points world = {Vector3d(10, 0, 0), Vector3d(0, 10, 0), Vector3d(0, 0, 10)};
  std::mt19937_64 rng(31);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<P3PPose> poses;
  for (double offset : {0.0, 1e-14, 1e-12, 1e-9, 1e-6}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Matrix3d R = trial == 0 ? Matrix3d::Identity() : random_rotation(rng);
      const Scene s = scene_from(world, R, offset * Vector3d(n(rng), n(rng), n(rng)));
      p3p(s.bearings, s.world, &poses);
      EXPECT_TRUE(contains_true_pose(poses, s, 1e-7)) << "offset " << offset;
      expect_valid_solutions(s.bearings, s.world, poses);
    }
  }
}

TEST(P3P, EquilateralBeaconsSeenFromTheirAxisAreSolved) {
  const double r = 20.0;
  const Points world = {Vector3d(r, 0, 0), Vector3d(-0.5 * r, 0.5 * std::sqrt(3.0) * r, 0),
                        Vector3d(-0.5 * r, -0.5 * std::sqrt(3.0) * r, 0)};
  std::mt19937_64 rng(37);
  std::vector<P3PPose> poses;
  for (double height : {-50.0, -3.0, 0.5, 1.0, 2.0, 10.0, 20.0, 100.0, 1000.0}) {
    const Scene s = scene_from(world, random_rotation(rng), Vector3d(0, 0, height));
    p3p(s.bearings, s.world, &poses);
    EXPECT_TRUE(contains_true_pose(poses, s, 1e-7)) << "height " << height;
    expect_valid_solutions(s.bearings, s.world, poses);
  }
}

// Symmetric beacon triangles make generator conics singular and the pencil's cubic
// ill-conditioned: an equilateral triangle seen from (near) its axis, an isosceles one from
// (near) its symmetry plane, placed and seen in random poses.
TEST(P3P, NearlySymmetricScenesAreSolved) {
  std::mt19937_64 rng(43);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<P3PPose> poses;
  for (int trial = 0; trial < 4000; ++trial) {
    const bool equilateral = trial % 2 == 0;
    const double r = 10.0 + 20.0 * std::abs(u(rng));
    const double apex = equilateral ? 0.5 * std::sqrt(3.0) : 0.3 + std::abs(u(rng));
    Points world = {Vector3d(0, r * apex, 0), Vector3d(-0.5 * r, 0, 0), Vector3d(0.5 * r, 0, 0)};
    const double offset = trial % 8 < 2 ? 0.0 : std::pow(10.0, -14.0 + 11.0 * std::abs(u(rng)));
    Vector3d centre = equilateral ? Vector3d(offset, offset, 60.0 * u(rng)) +
                                        (world[0] + world[1] + world[2]) / 3.0
                                  : Vector3d(offset, 40.0 * u(rng), 40.0 * u(rng));
    const Matrix3d R_world = random_rotation(rng);
    const Vector3d t_world(100.0 * u(rng), 100.0 * u(rng), 10.0 * u(rng));
    for (Vector3d& x : world) x = R_world * x + t_world;
    centre = R_world * centre + t_world;
    const bool clear = std::all_of(world.begin(), world.end(),
                                   [&](const Vector3d& x) { return (x - centre).norm() > 0.5; });
    if (!clear) continue;
    const Matrix3d R = trial % 3 == 0 ? Matrix3d::Identity() : random_rotation(rng);
    const Scene s = scene_from(world, R, centre);
    p3p(s.bearings, s.world, &poses);
    EXPECT_TRUE(contains_true_pose(poses, s, kPoseTolerance)) << "trial " << trial;
    expect_valid_solutions(s.bearings, s.world, poses);
  }
}

TEST(P3P, NonUnitBearingsGiveLambdasThatScaleTheirBearings) {
  std::mt19937_64 rng(3);
  const Scene s = random_scene(rng, Placement::kAnywhere);
  Points scaled = s.bearings;
  const std::array<double, 3> k = {0.5, 3.0, 1e3};
  for (int i = 0; i < 3; ++i) scaled[i] *= k[i];
  std::vector<P3PPose> poses;
  p3p(scaled, s.world, &poses);
  ASSERT_TRUE(contains_true_pose(poses, s, 1e-9));
  expect_valid_solutions(scaled, s.world, poses);
  for (const P3PPose& p : poses) {
    for (int i = 0; i < 3; ++i) {
      const Vector3d x = p.sensor_T_world.rotation() * s.world[i] + p.sensor_T_world.translation();
      EXPECT_NEAR(x.norm(), p.lambda[i] * k[i], 1e-9 * x.norm());
    }
  }
}

TEST(P3P, TinyAndHugeBearingVectorsAreSolved) {
  std::mt19937_64 rng(41);
  const Scene s = random_scene(rng, Placement::kGroundVehicle);
  const std::array<double, 3> k = {1e-200, 1e200, 1.0};
  Points scaled = s.bearings;
  for (int i = 0; i < 3; ++i) scaled[i] *= k[i];
  std::vector<P3PPose> poses;
  p3p(scaled, s.world, &poses);
  ASSERT_TRUE(contains_true_pose(poses, s, 1e-9));
  for (const P3PPose& p : poses) {
    for (int i = 0; i < 3; ++i) {
      const Vector3d x = p.sensor_T_world.rotation() * s.world[i] + p.sensor_T_world.translation();
      EXPECT_NEAR(x.norm(), p.lambda[i] * k[i], 1e-9 * x.norm());
    }
  }
}

TEST(P3P, OutputsAreClearedFirst) {
  std::mt19937_64 rng(5);
  const Scene s = random_scene(rng, Placement::kGroundVehicle);
  std::vector<P3PPose> poses(7);
  std::vector<Vector3d> lambdas(7);
  std::vector<P3PAssociatedPose> all(31);
  const int n_poses = p3p(s.bearings, s.world, &poses);
  const int n_lambdas = p3p_distances(s.bearings, s.world, &lambdas);
  const int n_all = p3p_all_associations(s.bearings, s.world, &all);
  EXPECT_EQ(n_poses, static_cast<int>(poses.size()));
  EXPECT_EQ(n_lambdas, static_cast<int>(lambdas.size()));
  EXPECT_EQ(n_all, static_cast<int>(all.size()));
  EXPECT_GE(n_poses, 1);
  EXPECT_LE(poses.size(), 4u);
  EXPECT_LE(all.size(), 24u);
  const Points collinear = {Vector3d(0, 0, 0), Vector3d(1, 1, 1), Vector3d(2, 2, 2)};
  EXPECT_EQ(p3p(s.bearings, collinear, &poses), 0);
  EXPECT_TRUE(poses.empty());
}

// Independent root finder: for each sign pair, λ1 and λ2 follow from λ0 through the equations of
// pairs (0,1) and (0,2); a dense scan of the third equation over λ0, then bisection.
std::vector<Vector3d> scan_for_roots(const Points& f, const Points& x) {
  const double c01 = f[0].dot(f[1]), c02 = f[0].dot(f[2]), c12 = f[1].dot(f[2]);
  const double a01 = (x[0] - x[1]).squaredNorm(), a02 = (x[0] - x[2]).squaredNorm();
  const double a12 = (x[1] - x[2]).squaredNorm();
  const double top =
      std::min(std::sqrt(a01 / (1.0 - c01 * c01)), std::sqrt(a02 / (1.0 - c02 * c02)));
  std::vector<Vector3d> roots;
  for (int s1 : {-1, 1}) {
    for (int s2 : {-1, 1}) {
      auto lambdas = [&](double l0) {
        const double l1 = c01 * l0 + s1 * std::sqrt(std::max(0.0, a01 - l0 * l0 * (1 - c01 * c01)));
        const double l2 = c02 * l0 + s2 * std::sqrt(std::max(0.0, a02 - l0 * l0 * (1 - c02 * c02)));
        return Vector3d(l0, l1, l2);
      };
      auto g = [&](double l0) {
        const Vector3d l = lambdas(l0);
        return l[1] * l[1] + l[2] * l[2] - 2 * c12 * l[1] * l[2] - a12;
      };
      constexpr int kSamples = 200000;
      double prev_x = 0.0, prev_g = g(0.0);
      for (int i = 1; i <= kSamples; ++i) {
        const double xi = top * i / kSamples;
        const double gi = g(xi);
        if ((prev_g < 0) != (gi < 0)) {
          double lo = prev_x, hi = xi, glo = prev_g;
          for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
            const double mid = 0.5 * (lo + hi);
            const double gm = g(mid);
            if ((gm < 0) == (glo < 0)) {
              lo = mid;
              glo = gm;
            } else {
              hi = mid;
            }
          }
          const Vector3d l = lambdas(0.5 * (lo + hi));
          if (l.minCoeff() > 0.0) roots.push_back(l);
        }
        prev_x = xi;
        prev_g = gi;
      }
    }
  }
  return roots;
}

TEST(P3P, DenseScanFindsNoPositiveRootThatTheSolverMisses) {
  std::mt19937_64 rng(424242);
  std::vector<Vector3d> lambdas;
  int scan_roots = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Scene s =
        random_scene(rng, trial % 2 == 0 ? Placement::kAnywhere : Placement::kGroundVehicle);
    p3p_distances(s.bearings, s.world, &lambdas);
    for (const Vector3d& root : scan_for_roots(s.bearings, s.world)) {
      ++scan_roots;
      const bool found = std::any_of(lambdas.begin(), lambdas.end(), [&](const Vector3d& l) {
        return (l - root).cwiseAbs().maxCoeff() <= 1e-5 * root.maxCoeff();
      });
      EXPECT_TRUE(found) << "trial " << trial << ": scan root " << root.transpose();
    }
  }
  EXPECT_GT(scan_roots, 300);
}

bool same_pose(const P3PPose& a, const P3PPose& b) {
  return a.sensor_T_world.rotation() == b.sensor_T_world.rotation() &&
         a.sensor_T_world.translation() == b.sensor_T_world.translation() && a.lambda == b.lambda;
}

TEST(P3P, SixAssociationsAreExactlyTheUnionOfThePerAssociationCalls) {
  std::mt19937_64 rng(99);
  std::vector<P3PAssociatedPose> all;
  std::vector<P3PPose> single;
  for (int trial = 0; trial < 2000; ++trial) {
    const Scene s =
        random_scene(rng, trial % 2 == 0 ? Placement::kAnywhere : Placement::kGroundVehicle);
    p3p_all_associations(s.bearings, s.world, &all);
    std::size_t next = 0;
    std::array<int, 3> m = {0, 1, 2};
    do {
      const Points permuted = {s.bearings[m[0]], s.bearings[m[1]], s.bearings[m[2]]};
      p3p(permuted, s.world, &single);
      for (const P3PPose& p : single) {
        ASSERT_LT(next, all.size()) << "trial " << trial;
        EXPECT_EQ(all[next].association, m);
        EXPECT_TRUE(same_pose(all[next].pose, p)) << "trial " << trial;
        ++next;
      }
    } while (std::next_permutation(m.begin(), m.end()));
    EXPECT_EQ(next, all.size()) << "trial " << trial;
    const bool truth = std::any_of(all.begin(), all.end(), [&](const P3PAssociatedPose& a) {
      return a.association == std::array<int, 3>{0, 1, 2} && pose_matches(a.pose, s, 1e-6);
    });
    EXPECT_TRUE(truth) << "trial " << trial;
  }
}

TEST(P3P, ShuffledMeasurementsAreAssociatedBackToTheirBeacons) {
  std::mt19937_64 rng(1234);
  std::vector<P3PAssociatedPose> all;
  for (int trial = 0; trial < 1000; ++trial) {
    const Scene s = random_scene(rng, Placement::kGroundVehicle);
    std::array<int, 3> beacon_of = {0, 1, 2};  // measurement j sees beacon beacon_of[j]
    std::shuffle(beacon_of.begin(), beacon_of.end(), rng);
    Points shuffled;
    std::array<int, 3> truth{};
    for (int j = 0; j < 3; ++j) {
      shuffled[j] = s.bearings[beacon_of[j]];
      truth[beacon_of[j]] = j;
    }
    p3p_all_associations(shuffled, s.world, &all);
    EXPECT_LE(all.size(), 24u);
    const bool found = std::any_of(all.begin(), all.end(), [&](const P3PAssociatedPose& a) {
      return a.association == truth && pose_matches(a.pose, s, kPoseTolerance);
    });
    EXPECT_TRUE(found) << "trial " << trial;
    for (const P3PAssociatedPose& a : all) {
      const Points seen = {shuffled[a.association[0]], shuffled[a.association[1]],
                           shuffled[a.association[2]]};
      expect_valid_solutions(seen, s.world, {a.pose});
    }
  }
}

TEST(P3P, RandomBearingsAndPointsNeverGiveInvalidSolutions) {
  // Not a scene: unrelated unit vectors and points, where most systems have no solution.
  std::mt19937_64 rng(77);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<P3PPose> poses;
  int total = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Points f, x;
    for (int i = 0; i < 3; ++i) {
      f[i] = Vector3d(n(rng), n(rng), n(rng)).normalized();
      x[i] = 30.0 * Vector3d(n(rng), n(rng), n(rng));
    }
    total += p3p(f, x, &poses);
    expect_valid_solutions(f, x, poses);
  }
  EXPECT_GT(total, 0);
}

TEST(P3P, CollinearWorldPointsGiveNoSolution) {
  std::mt19937_64 rng(13);
  std::vector<P3PPose> poses;
  std::vector<P3PAssociatedPose> all;
  for (int trial = 0; trial < 100; ++trial) {
    Scene s = random_scene(rng, Placement::kAnywhere);
    s.world[2] = s.world[0] + 0.37 * (s.world[1] - s.world[0]);
    for (int i = 0; i < 3; ++i)
      s.bearings[i] = (s.R_sensor_world * s.world[i] + s.t_sensor_world).normalized();
    EXPECT_EQ(p3p(s.bearings, s.world, &poses), 0);
    EXPECT_EQ(p3p_all_associations(s.bearings, s.world, &all), 0);
  }
}

TEST(P3P, NearlyCollinearWorldPointsGiveOnlyValidSolutions) {
  std::mt19937_64 rng(17);
  std::vector<P3PPose> poses;
  for (double height : {1e-3, 1e-6, 1e-8, 1e-9, 1e-10, 1e-12}) {
    for (int trial = 0; trial < 50; ++trial) {
      Scene s = random_scene(rng, Placement::kAnywhere);
      const Vector3d side = s.world[1] - s.world[0];
      s.world[2] = s.world[0] + 0.37 * side + height * side.norm() * side.unitOrthogonal();
      for (int i = 0; i < 3; ++i)
        s.bearings[i] = (s.R_sensor_world * s.world[i] + s.t_sensor_world).normalized();
      p3p(s.bearings, s.world, &poses);
      for (const P3PPose& p : poses) {
        ASSERT_TRUE(p.sensor_T_world.rotation().allFinite() &&
                    p.sensor_T_world.translation().allFinite() && p.lambda.allFinite());
        EXPECT_LE(max_relative_residual(s.bearings, s.world, p.lambda), kResidualTolerance);
      }
    }
  }
}

TEST(P3P, CoincidentWorldPointsGiveNoSolution) {
  const Points world = {Vector3d(1, 2, 3), Vector3d(1, 2, 3), Vector3d(10, 0, 0)};
  const Points bearings = {Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)};
  std::vector<P3PPose> poses;
  EXPECT_EQ(p3p(bearings, world, &poses), 0);
  const Points same = {Vector3d(1, 2, 3), Vector3d(1, 2, 3), Vector3d(1, 2, 3)};
  EXPECT_EQ(p3p(bearings, same, &poses), 0);
}

TEST(P3P, CoincidentBearingsGiveNoSolution) {
  std::mt19937_64 rng(19);
  std::vector<P3PPose> poses;
  std::vector<P3PAssociatedPose> all;
  for (int trial = 0; trial < 100; ++trial) {
    Scene s = random_scene(rng, Placement::kAnywhere);
    s.bearings[trial % 3] = s.bearings[(trial + 1) % 3];
    EXPECT_EQ(p3p(s.bearings, s.world, &poses), 0);
    EXPECT_EQ(p3p_all_associations(s.bearings, s.world, &all), 0);
    s.bearings = {s.bearings[0], s.bearings[0], s.bearings[0]};
    EXPECT_EQ(p3p(s.bearings, s.world, &poses), 0);
  }
}

TEST(P3P, ZeroOrNonFiniteInputsGiveNoSolution) {
  std::mt19937_64 rng(23);
  const Scene s = random_scene(rng, Placement::kGroundVehicle);
  std::vector<P3PPose> poses;
  std::vector<Vector3d> lambdas;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vector3d& bad : {Vector3d(0, 0, 0), Vector3d(nan, 0, 1), Vector3d(inf, 1, 0)}) {
    for (int i = 0; i < 3; ++i) {
      Points f = s.bearings;
      f[i] = bad;
      EXPECT_EQ(p3p(f, s.world, &poses), 0);
      EXPECT_EQ(p3p_distances(f, s.world, &lambdas), 0);
      if (bad.allFinite()) continue;
      Points x = s.world;
      x[i] = bad;
      EXPECT_EQ(p3p(s.bearings, x, &poses), 0);
    }
  }
}

TEST(P3P, SensorOnTheDangerCylinderGivesValidSolutionsNearTheTruth) {
  // The danger cylinder (through the circumcircle of the beacons, perpendicular to their plane)
  // makes the true solution a double root: λ is then only determined to about sqrt(ε).
  std::mt19937_64 rng(29);
  const Points world = {Vector3d(0, 0, 0), Vector3d(40, 0, 0), Vector3d(10, 30, 0)};
  // Circumcentre of the triangle and radius.
  const Vector3d a = world[1] - world[0], b = world[2] - world[0];
  const Vector3d n = a.cross(b);
  const Vector3d centre = world[0] + (b.squaredNorm() * n.cross(a) + a.squaredNorm() * b.cross(n)) /
                                         (2 * n.squaredNorm());
  const double radius = (world[0] - centre).norm();
  std::uniform_real_distribution<double> u(0.0, 2.0 * std::numbers::pi);
  std::vector<P3PPose> poses;
  for (int trial = 0; trial < 200; ++trial) {
    const double phi = u(rng);
    const Vector3d sensor = centre + radius * Vector3d(std::cos(phi), std::sin(phi), 0) +
                            Vector3d(0, 0, 10.0 + 10.0 * u(rng));
    const Matrix3d R = random_rotation(rng);
    const Vector3d t = -R * sensor;
    Points bearings;
    for (int i = 0; i < 3; ++i) bearings[i] = (R * world[i] + t).normalized();
    p3p(bearings, world, &poses);
    expect_valid_solutions(bearings, world, poses);
    EXPECT_TRUE(contains_true_pose(poses, Scene{world, R, t, bearings, {}}, 1e-4))
        << "trial " << trial;
  }
}

}  // namespace
}  // namespace setloc
