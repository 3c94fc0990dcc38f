// The observer when the vehicle drives past a beacon: predicted distances
// reach 0, and the engine must still hold the truth at every stop, whatever
// the method, and say "empty" only when it is proven.
#include <gtest/gtest.h>

#include <random>

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

using testing::covered;
using testing::scaled;

// Beacons (0,0,1.5), (30,5,2), (5,30,1); the sensor starts at (-3, 0.3, 1.5)
// heading +x and stops four times 1 m apart, passing 0.3 m from beacon 0;
// exact measurements, odometry 1.0 +- 0.01, model noise 0.5, tracked.
SimulatedScene drive_past_beacon() {
  SimulatedScene sim;
  Scene& s = sim.scene;
  s.beacons = {Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(30, 5, 2), Eigen::Vector3d(5, 30, 1)};
  s.model_noise = 0.5;
  Eigen::Vector3d sensor(-3.0, 0.3, 1.5);
  for (int stop = 0; stop < 4; ++stop) {
    Stop st;
    st.measurements.resize(3);
    if (stop > 0) st.odometry = 1.0;
    Eigen::Vector3d r;
    for (int k = 0; k < 3; ++k) {
      st.measurements[k] = direction_of(s.beacons[k] - sensor);
      r[k] = (s.beacons[k] - sensor).norm();
    }
    s.stops.push_back(st);
    sim.r.push_back(r);
    sim.association.push_back({0, 1, 2});
    sensor.x() += 1.0;
  }
  return sim;
}

TEST(NearBeacon, TheIssuesSceneHoldsTheTruthAtEveryStopWithEveryMethod) {
  const SimulatedScene sim = drive_past_beacon();
  EXPECT_NEAR(sim.r[3][0], 0.3, 1e-12);
  for (const PavingMethod method :
       {PavingMethod::kContract, PavingMethod::kBisect, PavingMethod::kHc4}) {
    LocateOptions lo;
    lo.all_stops = true;
    lo.keep_boxes = true;
    lo.method = method;
    const LocateResult r = locate(sim.scene, lo);
    EXPECT_NE(r.status, LocateStatus::kEmpty) << r.message;
    ASSERT_EQ(r.stops.size(), 4u);
    for (int s = 0; s < 4; ++s)
      EXPECT_TRUE(covered(r.stops[s], {0, 1, 2}, sim.r[s])) << "stop " << s;
    EXPECT_EQ(r.stats.empty_overturned, 0u);
  }
}

// Near-pass scenes: paths 0.15-1.5 m from a beacon at the sensor's height,
// model noise 0.3-0.8 m with the true motion off the line by up to it,
// angle and odometry errors at their bounds.
SimulationOptions near_pass(bool tracked, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SimulationOptions o;
  o.stops = 5;
  o.tracked = tracked;
  o.pass_distance = 0.15 + 1.35 * u(rng);
  o.model_noise = 0.3 + 0.5 * u(rng);
  o.angle_errors = ErrorDraw::kAtBound;
  o.odometry_errors = ErrorDraw::kAtBound;
  o.range_max = 100.0;
  return o;
}

struct Tally {
  int scenes = 0, stops = 0, missed = 0, empty = 0, incomplete = 0, overturned = 0, rechecked = 0;
  int below_range = 0;  // stops whose true distance fell below the initial range
  int bisect_missed = 0, bisect_only = 0, compared = 0;
  int not_enclosed = 0;       // the covering candidate's position box misses the true position
  int bisect_incomplete = 0;  // bisect runs that hit the box limit
};

void tally(const SimulatedScene& sim, const LocateResult& r, Tally* t, bool count_stops) {
  if (r.status == LocateStatus::kEmpty) ++t->empty;
  if (r.status == LocateStatus::kIncomplete) ++t->incomplete;
  t->overturned += static_cast<int>(r.stats.empty_overturned);
  t->rechecked += static_cast<int>(r.stats.empty_rechecked);
  for (std::size_t s = 0; s < r.stops.size(); ++s) {
    if (!count_stops) continue;
    ++t->stops;
    if (sim.r[s].minCoeff() < sim.scene.range_min) ++t->below_range;
    const testing::Coverage cov = testing::coverage(r.stops[s], sim.association[s], sim.r[s],
                                                    sim.world_T_vehicle[s].translation());
    if (!cov.in) ++t->missed;
    if (cov.in && !cov.enclosed) ++t->not_enclosed;
  }
}

// The truth is in a candidate of the true association at every stop, for the
// contract method (the distance set's separator) and for HC4 at the default
// epsilon (both counted in the same tally); then bisect and contract at a
// coarser epsilon, stop by stop: every stop where a bisect candidate holds
// the truth has a contract candidate holding it too.
// The bisect comparison runs on every scene (untracked, bisect pairs every
// candidate with six associations at every stop, and its natural inclusion
// function keeps many more boxes: a run may end incomplete at the box limit;
// the stops it completed are compared).
Tally run_near_passes(std::uint64_t seed, int scenes, bool tracked) {
  std::mt19937_64 rng(seed);
  Tally t;
  for (int i = 0; i < scenes; ++i) {
    const SimulatedScene sim = simulate_scene(near_pass(tracked, rng), &rng);
    ++t.scenes;
    LocateOptions lo;
    lo.all_stops = true;
    lo.keep_boxes = true;
    lo.threads = 1;
    tally(sim, locate(sim.scene, lo), &t, true);
    lo.method = PavingMethod::kHc4;
    tally(sim, locate(sim.scene, lo), &t, true);
    lo.method = PavingMethod::kContract;
    lo.epsilon = 0.4;
    const LocateResult fast = locate(sim.scene, lo);
    tally(sim, fast, &t, false);
    lo.method = PavingMethod::kBisect;
    lo.max_boxes = 200'000;
    const LocateResult plain = locate(sim.scene, lo);
    if (plain.status == LocateStatus::kIncomplete) ++t.bisect_incomplete;
    t.overturned += static_cast<int>(plain.stats.empty_overturned);
    if (plain.status == LocateStatus::kEmpty) ++t.empty;
    for (std::size_t s = 0; s < plain.stops.size(); ++s) {
      const bool in_plain = covered(plain.stops[s], sim.association[s], sim.r[s]);
      if (!in_plain) ++t.bisect_missed;
      if (s >= fast.stops.size()) continue;
      ++t.compared;
      if (in_plain && !covered(fast.stops[s], sim.association[s], sim.r[s])) ++t.bisect_only;
    }
  }
  return t;
}

void expect_guaranteed(const Tally& t) {
  EXPECT_EQ(t.missed, 0) << "of " << t.stops << " stops";
  EXPECT_EQ(t.not_enclosed, 0);
  EXPECT_EQ(t.bisect_missed, 0);
  EXPECT_EQ(t.bisect_only, 0) << "of " << t.compared << " stops compared";
  EXPECT_EQ(t.empty, 0);
  EXPECT_EQ(t.incomplete, 0);
  EXPECT_EQ(t.overturned, 0) << "of " << t.rechecked << " empty stops rechecked";
  EXPECT_GE(t.stops, 2 * 4 * t.scenes) << "scenes are followed over their stops, twice";
  EXPECT_GT(t.below_range, t.scenes / 4) << "the passes come closer than the initial range";
}

TEST(NearBeacon, TrackedPassesKeepTheTruthAtEveryStopAndAgreeWithBisect) {
  const Tally t = run_near_passes(1301, scaled(1500), true);
  expect_guaranteed(t);
  EXPECT_LT(t.bisect_incomplete, t.scenes / 5) << "bisect runs hitting the box limit";
}

TEST(NearBeacon, UntrackedPassesKeepTheTruthAtEveryStopAndAgreeWithBisect) {
  const Tally t = run_near_passes(1302, scaled(1500), false);
  expect_guaranteed(t);
  EXPECT_GT(t.compared, 2 * t.scenes) << t.bisect_incomplete << " bisect runs incomplete";
}

TEST(NearBeacon, AnEmptyStopIsRecheckedWithBisectBeforeItIsReported) {
  // Odometry 5 m off its 1 cm bound: a true contradiction, which bisect
  // confirms; the check is counted and overturns nothing.
  std::mt19937_64 rng(1303);
  SimulationOptions o;
  o.stops = 3;
  int empty = 0;
  for (int i = 0; i < 10; ++i) {
    SimulatedScene sim = simulate_scene(o, &rng);
    *sim.scene.stops[1].odometry += 5.0;
    LocateOptions lo;
    lo.all_stops = true;
    const LocateResult r = locate(sim.scene, lo);
    if (r.status != LocateStatus::kEmpty) continue;
    ++empty;
    EXPECT_EQ(r.stats.empty_rechecked, 1u);
    EXPECT_EQ(r.stats.empty_overturned, 0u);
  }
  EXPECT_GE(empty, 8);
}

}  // namespace
}  // namespace setloc

namespace setloc {
namespace {

TEST(NearBeacon, BeaconsCloserThanDoublePrecisionResolvesAreRejected) {
  // 2.3e-162 apart: |B_i - B_j| is a (subnormal-squared) positive double, so
  // the beacons do not "coincide", but d^2 rounds down to 0 in interval
  // arithmetic, and the analysis of g needs d^2 > 0.
  SimulationOptions o;
  std::mt19937_64 rng(1304);
  Scene s = simulate_scene(o, &rng).scene;
  s.beacons = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2.3e-162, 0, 0),
               Eigen::Vector3d(0, 2.3e-162, 0)};
  try {
    validate(s);
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("closer than double precision"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace setloc
