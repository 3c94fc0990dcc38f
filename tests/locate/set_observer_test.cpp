// The set observer on its own (include/setloc/locate/set_observer.hpp):
// init, predict and update driven by hand, without locate().
#include "setloc/locate/set_observer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "locate_testing.hpp"
#include "prediction.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

using testing::covered;
using testing::scaled;

Interval odometry_of(const Scene& s, int stop) {
  return locate_detail::odometry_interval(*s.stops[stop].odometry, s.odometry_error);
}

LocateOptions one_thread() {
  LocateOptions o;
  o.threads = 1;
  return o;
}

TEST(SetObserver, HoldsTheTruthAfterEveryPredictAndUpdate) {
  std::mt19937_64 rng(1401);
  SimulationOptions so;
  so.stops = 4;
  so.model_noise = 0.05;
  so.tracked = false;
  int missed = 0, stops = 0, narrowed = 0;
  for (int i = 0; i < scaled(200); ++i) {
    const SimulatedScene sim = simulate_scene(so, &rng);
    SetObserver obs(sim.scene, one_thread());
    EXPECT_EQ(obs.stop(), -1);
    ASSERT_TRUE(obs.init());
    EXPECT_EQ(obs.stop(), 0);
    std::size_t before = obs.candidates().candidates.size();
    if (!covered(obs.candidates(), sim.association[0], sim.r[0])) ++missed;
    for (int s = 1; s < so.stops; ++s) {
      obs.predict(odometry_of(sim.scene, s), decimal_bound(sim.scene.model_noise));
      ASSERT_TRUE(obs.update(s));
      EXPECT_EQ(obs.stop(), s);
      ++stops;
      if (!covered(obs.candidates(), sim.association[s], sim.r[s])) ++missed;
      for (const Candidate& c : obs.candidates().candidates) {
        EXPECT_GE(c.parent, 0);
        EXPECT_FALSE(c.box_list.empty());
      }
      if (obs.candidates().candidates.size() < before) ++narrowed;
      before = obs.candidates().candidates.size();
    }
    EXPECT_FALSE(obs.incomplete());
    EXPECT_EQ(obs.stats().empty_rechecked, 0u);
    EXPECT_EQ(obs.stats().uncovered_roots, 0u);
  }
  EXPECT_EQ(missed, 0) << "of " << stops << " later stops";
  EXPECT_GT(narrowed, scaled(200) / 2) << "the moves prune hypotheses";
}

TEST(SetObserver, GivesTheCandidatesLocateReports) {
  std::mt19937_64 rng(1402);
  SimulationOptions so;
  so.stops = 3;
  for (int i = 0; i < scaled(50); ++i) {
    const SimulatedScene sim = simulate_scene(so, &rng);
    LocateOptions lo = one_thread();
    lo.all_stops = true;
    lo.keep_boxes = true;
    const LocateResult r = locate(sim.scene, lo);
    SetObserver obs(sim.scene, lo);
    ASSERT_TRUE(obs.init());
    for (int s = 0; s < static_cast<int>(r.stops.size()); ++s) {
      if (s > 0) {
        obs.predict(odometry_of(sim.scene, s), decimal_bound(sim.scene.model_noise));
        ASSERT_TRUE(obs.update(s));
      }
      const auto& mine = obs.candidates().candidates;
      const auto& theirs = r.stops[s].candidates;
      ASSERT_EQ(mine.size(), theirs.size()) << "scene " << i << " stop " << s;
      for (std::size_t k = 0; k < mine.size(); ++k) {
        EXPECT_EQ(mine[k].association, theirs[k].association);
        EXPECT_EQ(mine[k].box_list.size(), theirs[k].box_list.size());
        for (int c = 0; c < 3; ++c) EXPECT_TRUE(mine[k].r_hull[c] == theirs[k].r_hull[c]);
      }
    }
  }
}

TEST(SetObserver, AnOdometryOutsideItsBoundEmptiesTheSetOnlyAfterBisectAgrees) {
  std::mt19937_64 rng(1403);
  SimulationOptions so;
  so.stops = 2;
  const SimulatedScene sim = simulate_scene(so, &rng);
  SetObserver obs(sim.scene, one_thread());
  ASSERT_TRUE(obs.init());
  ASSERT_FALSE(obs.candidates().candidates.empty());
  // 30 m instead of about 1: no candidate survives.
  obs.predict(Interval(30.0, 30.01), Interval(0.0));
  ASSERT_TRUE(obs.update(1));
  EXPECT_TRUE(obs.candidates().candidates.empty());
  EXPECT_EQ(obs.stats().empty_rechecked, 1u);
  EXPECT_EQ(obs.stats().empty_overturned, 0u);
}

TEST(SetObserver, ALimitCutsTheStopShortAndKeepsThePreviousCandidates) {
  std::mt19937_64 rng(1405);
  SimulationOptions so;
  so.stops = 2;
  const SimulatedScene sim = simulate_scene(so, &rng);
  LocateOptions lo = one_thread();
  SetObserver probe(sim.scene, lo);
  ASSERT_TRUE(probe.init());
  const std::size_t first_stop = probe.stats().boxes_evaluated;
  lo.max_boxes = first_stop + 5;  // enough for stop 0, not for stop 1
  SetObserver obs(sim.scene, lo);
  ASSERT_TRUE(obs.init());
  const std::size_t candidates = obs.candidates().candidates.size();
  obs.predict(odometry_of(sim.scene, 1), Interval(0.0));
  EXPECT_FALSE(obs.update(1));
  EXPECT_TRUE(obs.incomplete());
  EXPECT_NE(obs.why().find("limit"), std::string::npos) << obs.why();
  EXPECT_EQ(obs.stop(), 0);
  EXPECT_EQ(obs.candidates().candidates.size(), candidates);
}

}  // namespace
}  // namespace setloc
