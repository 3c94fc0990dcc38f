// The set observer over stops (Bouvet & Garcia 2001, §4): prediction through the odometry,
// update with the new measurements, in tracked and untracked modes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

using testing::covered;
using testing::scaled;

struct Tally {
  int scenes = 0, stops_checked = 0, missed = 0, unique = 0, wrong_unique = 0, empty = 0;
  int candidates = 0, empty_positions = 0;  // candidates whose position box is empty
};

Tally run(std::uint64_t seed, int scenes, SimulationOptions o, LocateOptions lo) {
  std::mt19937_64 rng(seed);
  lo.keep_boxes = true;
  lo.threads = 1;
  Tally t;
  for (int i = 0; i < scenes; ++i) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const LocateResult r = locate(sim.scene, lo);
    ++t.scenes;
    if (r.status == LocateStatus::kEmpty) ++t.empty;
    for (std::size_t s = 0; s < r.stops.size(); ++s) {
      ++t.stops_checked;
      if (!covered(r.stops[s], sim.association[s], sim.r[s])) ++t.missed;
      for (const Candidate& c : r.stops[s].candidates) {
        ++t.candidates;
        const IVector3& p = c.enclosure.position;
        t.empty_positions += p[0].is_empty() || p[1].is_empty() || p[2].is_empty();
      }
    }
    if (r.status == LocateStatus::kUnique) {
      ++t.unique;
      const Candidate& c = r.stops.back().candidates.front();
      const int s = r.pose_stop;
      if (c.association != sim.association[s] || !c.contains(sim.r[s])) ++t.wrong_unique;
    }
  }
  return t;
}

SimulationOptions six_stops(bool tracked, double turn_deg) {
  SimulationOptions o;
  o.stops = 6;
  o.tracked = tracked;
  o.max_turn_deg = turn_deg;
  return o;
}

TEST(Observer, TrackedTruthIsInACandidateAtEveryStopAndNoUniqueAnswerIsWrong) {
  LocateOptions lo;
  lo.all_stops = true;
  const Tally t = run(11, scaled(1000), six_stops(true, 0.0), lo);
  EXPECT_EQ(t.missed, 0) << "of " << t.stops_checked << " stops";
  EXPECT_EQ(t.wrong_unique, 0);
  EXPECT_EQ(t.empty, 0);
  EXPECT_GT(t.unique, t.scenes / 2) << "six stops resolve most scenes";
  // A component proven to hold no pose (an empty sensor position) is no candidate.
  EXPECT_EQ(t.empty_positions, 0) << "of " << t.candidates << " candidates";
}

TEST(Observer, StoppingAtTheFirstUniqueCandidateGivesTheTruth) {
  const Tally t = run(12, scaled(1000), six_stops(true, 0.0), LocateOptions{});
  EXPECT_EQ(t.missed, 0);
  EXPECT_EQ(t.wrong_unique, 0);
}

void expect_covered_at_every_stop(std::uint64_t seed, int scenes, const SimulationOptions& o,
                                  LocateOptions lo = {}) {
  lo.all_stops = true;
  const Tally t = run(seed, scenes, o, lo);
  EXPECT_EQ(t.missed, 0) << "of " << t.stops_checked << " stops";
  EXPECT_EQ(t.empty_positions, 0) << "of " << t.candidates << " candidates";
  EXPECT_EQ(t.wrong_unique, 0);
}

TEST(Observer, UntrackedMeasurementsInAnyOrderAtEveryStopAreCovered) {
  expect_covered_at_every_stop(13, scaled(300), six_stops(false, 0.0));
}

TEST(Observer, TurnsOfTheVehicleAtStopsAreHandled) {
  expect_covered_at_every_stop(14, scaled(300), six_stops(true, 90.0));
}

TEST(Observer, ErrorsAtTheBoundsAndModelNoiseAreCovered) {
  SimulationOptions o = six_stops(true, 30.0);
  o.angle_errors = ErrorDraw::kAtBound;
  o.odometry_errors = ErrorDraw::kAtBound;
  o.model_noise = 0.05;
  expect_covered_at_every_stop(15, scaled(300), o);
}

// model_noise bounds the length of the drift, in any direction (docs/cli.md): a drift out of the
// rolling plane, on the ball's surface half of the time.
TEST(Observer, ABallOfModelNoiseOutOfTheRollingPlaneIsCovered) {
  SimulationOptions o = six_stops(true, 30.0);
  o.model_noise = 0.3;
  o.drift_in_space = true;
  expect_covered_at_every_stop(19, scaled(200), o);
}

TEST(Observer, HullPredictionAsInThePaperIsGuaranteedToo) {
  LocateOptions lo;
  lo.prediction = Prediction::kHull;
  expect_covered_at_every_stop(16, scaled(300), six_stops(true, 0.0), lo);
}

TEST(Observer, DistancesBelowTheInitialRangeAtALaterStopAreKept) {
  // The range bounds the initial box only: driving up to a beacon must not
  // lose the truth when a distance falls below range_min.
  Scene s;
  s.beacons = {Eigen::Vector3d(0, 0, 1.5), Eigen::Vector3d(30, 5, 2), Eigen::Vector3d(5, 30, 1)};
  s.range_min = 1.0;
  Eigen::Vector3d sensor(-3.0, 0.3, 1.5);  // heading +x, passes 0.3 m from beacon 1
  for (int stop = 0; stop < 4; ++stop) {
    Stop st;
    st.measurements.resize(3);
    if (stop > 0) st.odometry = 1.0;
    for (int k = 0; k < 3; ++k) st.measurements[k] = direction_of(s.beacons[k] - sensor);
    s.stops.push_back(st);
    sensor.x() += 1.0;
  }
  LocateOptions lo;
  lo.all_stops = true;
  lo.keep_boxes = true;
  const LocateResult r = locate(s, lo);
  ASSERT_EQ(r.stops.size(), 4u);
  Eigen::Vector3d last = sensor - Eigen::Vector3d(1.0, 0, 0);
  Eigen::Vector3d truth;
  for (int k = 0; k < 3; ++k) truth[k] = (s.beacons[k] - last).norm();
  EXPECT_LT(truth[0], 1.0);
  EXPECT_TRUE(covered(r.stops[3], {0, 1, 2}, truth));
}

TEST(Observer, OdometryFarOutsideItsBoundGivesEmptyWithTheStop) {
  std::mt19937_64 rng(17);
  SimulationOptions o = six_stops(true, 0.0);
  o.stops = 3;
  int empty = 0;
  for (int i = 0; i < 20; ++i) {
    SimulatedScene sim = simulate_scene(o, &rng);
    *sim.scene.stops[1].odometry += 5.0;  // 5 m off with a 1 cm bound
    LocateOptions lo;
    lo.all_stops = true;
    const LocateResult r = locate(sim.scene, lo);
    if (r.status == LocateStatus::kEmpty) {
      ++empty;
      EXPECT_EQ(r.stops.size(), 2u);
      EXPECT_NE(r.message.find("stop 1"), std::string::npos) << r.message;
      EXPECT_NE(r.message.find("odometry"), std::string::npos) << r.message;
    }
  }
  EXPECT_GE(empty, 18);
}

// Options no draw can meet throw instead of spinning: study3d --stops 60 hung in the start-pose
// loop (no start within 60 m keeps 59 m of path inside every beacon's range).
TEST(Simulation, OptionsNoDrawCanMeetThrowInsteadOfHanging) {
  std::mt19937_64 rng(3);
  SimulationOptions o;
  o.stops = 100;
  EXPECT_THROW(simulate_scene(o, &rng), InvalidInput);
  o = SimulationOptions();
  o.beacon_min_separation = 70.0;  // above the maximum
  EXPECT_THROW(simulate_scene(o, &rng), InvalidInput);
  SiteOptions site;
  site.beacons = 8;
  site.site_size = 1.0;  // eight beacons 2 m apart do not fit
  EXPECT_THROW(simulate_site(site, &rng), InvalidInput);
  // what can be met still is, with the same draws
  o = SimulationOptions();
  o.stops = 40;
  EXPECT_NO_THROW(simulate_scene(o, &rng));
}

}  // namespace
}  // namespace setloc
