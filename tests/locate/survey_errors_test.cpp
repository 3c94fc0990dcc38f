// Targets off their beacons (target_error) and surveyed beacons (beacon_error):
// seeded scenes whose directions are of points up to e from the beacons, or
// whose stated beacons are off the true ones by up to e in each coordinate;
// the truth lies in a candidate of its association at every stop, and its
// position in that candidate's position box, for every method.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/locate/target_error.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Vector3d unit(double az_deg, double el_deg) {
  const double a = az_deg * kDeg, e = el_deg * kDeg;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

TEST(TargetError, TheAngleToAPointWithinEOfABeaconIsWithinTheBound) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0), dist(0.01, 50.0), err(0.0, 0.5);
  int checked = 0;
  for (int trial = 0; trial < 100000; ++trial) {
    const double r = dist(rng), e = err(rng);
    Eigen::Vector3d off(u(rng), u(rng), u(rng));
    if (off.norm() < 1e-9) continue;
    off *= e / off.norm();
    const Eigen::Vector3d b(r, 0.0, 0.0), p = b + off;
    const double angle = std::acos(std::clamp(b.normalized().dot(p.normalized()), -1.0, 1.0));
    const double t = target_angle(e, Interval(r * (1.0 - 1e-12), r * (1.0 + 1e-12)));
    if (e < r) {
      EXPECT_LE(angle, t + 1e-12) << r << " " << e;
    }
    if (e >= r * (1.0 - 1e-12)) {
      EXPECT_GE(t, 3.14159);
    }
    ++checked;
  }
  EXPECT_GT(checked, 99000);
  // atan(e / r) is not enough: the tangent to the ball is at asin(e / r).
  EXPECT_GT(target_angle(1.0, Interval(2.0)), std::atan(0.5));
}

TEST(TargetError, WidenedCosinesHoldEveryPairOfDirectionsWithinTheirAngles) {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> az(-180.0, 180.0), el(-80.0, 80.0), t(0.0, 0.3), u(-1, 1);
  int failures = 0;
  for (int trial = 0; trial < 50000; ++trial) {
    const Eigen::Vector3d d1 = unit(az(rng), el(rng)), d2 = unit(az(rng), el(rng));
    const double c = 2.0 * d1.dot(d2);
    const Interval a(c - 1e-9, c + 1e-9);
    const double ti = t(rng), tj = t(rng);
    const Interval w = widen_two_cos(a, ti + tj);
    // directions rotated away from d1, d2 by at most ti, tj
    Eigen::Vector3d axis1(u(rng), u(rng), u(rng)), axis2(u(rng), u(rng), u(rng));
    const Eigen::Vector3d e1 = Eigen::AngleAxisd(ti * std::fabs(u(rng)), axis1.normalized()) * d1;
    const Eigen::Vector3d e2 = Eigen::AngleAxisd(tj * std::fabs(u(rng)), axis2.normalized()) * d2;
    if (!w.contains(2.0 * e1.dot(e2))) ++failures;
  }
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(widen_two_cos(Interval(1.0), 4.0), Interval(-2.0, 2.0));
}

struct Tally {
  int stops = 0, missed = 0, not_enclosed = 0, empty = 0;
};

void tally(const SimulatedScene& sim, const LocateResult& r, Tally* t) {
  if (r.status == LocateStatus::kEmpty) ++t->empty;
  for (std::size_t s = 0; s < r.stops.size(); ++s) {
    ++t->stops;
    const testing::Coverage cov = testing::coverage(r.stops[s], sim.association[s], sim.r[s],
                                                    sim.world_T_vehicle[s].translation());
    if (!cov.in) ++t->missed;
    if (cov.in && !cov.enclosed) ++t->not_enclosed;
  }
}

struct Tallies {
  Tally contract, hc4, bisect;
};

// Contract on every scene, HC4 and bisect (at a coarser epsilon) on every fifth.
void locate_with_every_method(const SimulatedScene& sim, int n, Tallies* t) {
  LocateOptions lo;
  lo.all_stops = true;
  lo.threads = 1;
  tally(sim, locate(sim.scene, lo), &t->contract);
  if (n % 5 != 0) return;
  lo.method = PavingMethod::kHc4;
  tally(sim, locate(sim.scene, lo), &t->hc4);
  lo.method = PavingMethod::kBisect;
  lo.epsilon = 0.4;
  tally(sim, locate(sim.scene, lo), &t->bisect);
}

void expect_truth_kept(const Tallies& t, int scenes) {
  EXPECT_EQ(t.contract.missed, 0);
  EXPECT_EQ(t.contract.not_enclosed, 0);
  EXPECT_EQ(t.contract.empty, 0);
  EXPECT_EQ(t.hc4.missed, 0);
  EXPECT_EQ(t.bisect.missed, 0);
  EXPECT_EQ(t.bisect.empty, 0);
  EXPECT_EQ(t.contract.stops, 3 * scenes);
}

// The directions of points up to e from the beacons (at e exactly on every other stop), each
// angle then off by up to the scene's bound.
void sight_off_target(SimulatedScene* sim, double e, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scene& s = sim->scene;
  s.target_error = e;
  for (std::size_t i = 0; i < s.stops.size(); ++i) {
    const Pose sensor_T_world = sim->world_T_sensor[i].inverse();
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d off(u(*rng), u(*rng), u(*rng));
      off *= (i % 2 ? e : e * std::fabs(u(*rng))) / off.norm();
      Direction d = direction_of(sensor_T_world * (s.beacons[k] + off));
      d.azimuth_deg += u(*rng) * s.azimuth_error_arcsec / 3600.0;
      d.elevation_deg += u(*rng) * s.elevation_error_arcsec / 3600.0;
      s.stops[i].measurements[sim->association[i][k]] = d;
    }
  }
}

TEST(TargetError, TheTruthStaysInACandidateWhenTargetsAreOffTheirBeacons) {
  std::mt19937_64 rng(1602);
  SimulationOptions o;
  o.stops = 3;
  o.azimuth_error_arcsec = o.elevation_error_arcsec = 30.0;
  Tallies t;
  const int scenes = testing::scaled(150);
  for (int n = 0; n < scenes; ++n) {
    SimulatedScene sim = simulate_scene(o, &rng);
    sight_off_target(&sim, n % 3 == 0 ? 0.002 : n % 3 == 1 ? 0.01 : 0.05, &rng);
    locate_with_every_method(sim, n, &t);
  }
  expect_truth_kept(t, scenes);
}

TEST(BeaconError, TheTruthStaysInACandidateWhenBeaconsArePerturbedWithinTheBound) {
  std::mt19937_64 rng(1603);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  SimulationOptions o;
  o.stops = 3;
  Tallies t;
  const int scenes = testing::scaled(150);
  for (int n = 0; n < scenes; ++n) {
    SimulatedScene sim = simulate_scene(o, &rng);
    const double e = n % 3 == 0 ? 0.001 : n % 3 == 1 ? 0.005 : 0.05;
    // The stated beacons: the true ones moved within +-e in each coordinate, at a corner of the
    // box on every other scene, with per-beacon bounds on every third.
    sim.scene.beacon_error.assign(3, 0.0);
    for (int k = 0; k < 3; ++k) {
      const double ek = n % 3 == 2 ? e * (k + 1) / 3.0 : e;
      sim.scene.beacon_error[k] = ek;
      for (int c = 0; c < 3; ++c)
        sim.scene.beacons[k][c] += n % 2 ? ek * (u(rng) < 0 ? -1.0 : 1.0) : ek * u(rng);
    }
    locate_with_every_method(sim, n, &t);
  }
  expect_truth_kept(t, scenes);
}

TEST(BeaconError, BeaconsThatMayCoincideWithinTheirBoundsAreRejected) {
  Scene s;
  s.beacons = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0, 1, 0)};
  s.stops.resize(1);
  s.stops[0].measurements.resize(3);
  s.beacon_error = {0.3, 0.3, 0.0};
  EXPECT_THROW(validate(s), InvalidInput);
  s.beacon_error = {0.2, 0.2, 0.0};
  EXPECT_NO_THROW(validate(s));
}

}  // namespace
}  // namespace setloc
