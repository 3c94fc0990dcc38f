// The set observer on its own (include/setloc/locate/set_observer.hpp):
// init, predict and update driven by hand, without locate().
#include "setloc/locate/set_observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <stop_token>
#include <thread>

#include "locate_testing.hpp"
#include "prediction.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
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

// A seeded scene of `stops` stops with the simulation's defaults.
SimulatedScene one_scene(std::uint64_t seed, int stops) {
  std::mt19937_64 rng(seed);
  SimulationOptions so;
  so.stops = stops;
  return simulate_scene(so, &rng);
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

// Whether two candidates' boxes meet (touching included): then they are one connected region.
bool boxes_meet(const Candidate& a, const Candidate& b) {
  if (intersect(a.r_hull, b.r_hull).is_empty()) return false;
  for (const DistanceBox& x : a.box_list)
    for (const DistanceBox& y : b.box_list)
      if (!intersect(x, y).is_empty()) return true;
  return false;
}

// One candidate per connected region of an association at every stop: parents whose predicted
// sets overlap are paved as one set. Paved one by one, they gave the same region twice (a hunt:
// 66 of 1 550 long paths, most of them untracked), so `ambiguous` with one pose left, and untracked
// the copies doubled at every stop (17 078 candidates at stop 28 of a hunt's scene).
TEST(SetObserver, OneCandidatePerConnectedRegionOfAnAssociation) {
  std::mt19937_64 rng(1402);
  int stops = 0, split = 0;
  for (int i = 0; i < scaled(300); ++i) {
    SimulationOptions so;
    so.stops = 8;
    so.tracked = i % 3 == 0;
    so.azimuth_error_arcsec = so.elevation_error_arcsec = 20.0 + 10.0 * (i % 5);
    so.model_noise = i % 2 == 0 ? 0.0 : 0.05;
    so.max_turn_deg = 20.0;
    const SimulatedScene sim = simulate_scene(so, &rng);
    SetObserver obs(sim.scene, one_thread());
    ASSERT_TRUE(obs.init());
    for (int s = 1; s < so.stops; ++s) {
      const std::size_t parents = obs.candidates().candidates.size();
      obs.predict(odometry_of(sim.scene, s), decimal_bound(sim.scene.model_noise));
      ASSERT_TRUE(obs.update(s));
      ++stops;
      const auto& cs = obs.candidates().candidates;
      EXPECT_TRUE(covered(obs.candidates(), sim.association[s], sim.r[s])) << i << ", " << s;
      for (std::size_t a = 0; a < cs.size(); ++a) {
        EXPECT_LT(static_cast<std::size_t>(cs[a].parent), parents);
        for (std::size_t b = a + 1; b < cs.size(); ++b)
          if (cs[a].association == cs[b].association && boxes_meet(cs[a], cs[b])) ++split;
      }
    }
  }
  EXPECT_EQ(split, 0) << "pairs of candidates that are one region, over " << stops << " stops";
}

// Untracked, with loose bounds and a coarse epsilon, every stop's candidates stay those of its
// regions: paved parent by parent they doubled at every stop (a hunt's 28-stop scene: 17 078
// candidates, 4.9 s and 467 MB against a 1 s deadline; at 40 stops the hunt saw 24 GB and a kill).
TEST(SetObserver, UntrackedCandidatesDoNotMultiplyAlongAPath) {
  std::mt19937_64 rng(1403);
  std::size_t most = 0;
  for (int i = 0; i < scaled(6); ++i) {
    SimulationOptions so;
    so.stops = 28;
    so.step = i % 2 == 0 ? 0.0 : 0.001;  // standing (nearly) still: the predictions overlap most
    so.tracked = false;
    so.azimuth_error_arcsec = 300.0;
    so.elevation_error_arcsec = 0.0;
    so.model_noise = 0.5;
    so.odometry_error = 0.05;
    so.max_turn_deg = 20.0;
    const SimulatedScene sim = simulate_scene(so, &rng);
    LocateOptions o = one_thread();
    o.epsilon = 5.0;
    o.all_stops = true;
    const LocateResult r = locate(sim.scene, o);
    ASSERT_EQ(r.stops.size(), 28u) << i << ": " << r.message;  // not cut short by a limit
    for (int s = 0; s < 28; ++s) {
      most = std::max(most, r.stops[s].candidates.size());
      EXPECT_TRUE(covered(r.stops[s], sim.association[s], sim.r[s])) << i << ", " << s;
    }
  }
  std::printf("most candidates at a stop: %zu\n", most);
  EXPECT_LE(most, 64u);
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
  const SimulatedScene sim = one_scene(1403, 2);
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
  const SimulatedScene sim = one_scene(1405, 2);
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

// predict()'s alpha is a bound either way: a point interval [a, a] moves the distances by
// [-a, a], as [-a, a] itself does (it used to add [a, a], a shift that lost the truth).
TEST(SetObserver, ThePointModelNoiseIsABoundEitherWay) {
  std::mt19937_64 rng(1406);
  SimulationOptions so;
  so.stops = 2;
  int missed = 0;
  for (int i = 0; i < scaled(30); ++i) {
    const SimulatedScene sim = simulate_scene(so, &rng);
    SetObserver point(sim.scene, one_thread()), either_way(sim.scene, one_thread());
    ASSERT_TRUE(point.init());
    ASSERT_TRUE(either_way.init());
    point.predict(odometry_of(sim.scene, 1), Interval(0.3));
    either_way.predict(odometry_of(sim.scene, 1), Interval(-0.3, 0.3));
    ASSERT_TRUE(point.update(1));
    ASSERT_TRUE(either_way.update(1));
    if (!covered(point.candidates(), sim.association[1], sim.r[1])) ++missed;
    const auto& a = point.candidates().candidates;
    const auto& b = either_way.candidates().candidates;
    ASSERT_EQ(a.size(), b.size()) << "scene " << i;
    for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].r_hull, b[k].r_hull);
  }
  EXPECT_EQ(missed, 0);
}

// Calls out of order or with values the observer cannot use throw, instead of a crash or an
// empty set that would read as a proof.
TEST(SetObserver, MisuseThrowsInsteadOfAnEmptySet) {
  const SimulatedScene sim = one_scene(1407, 3);
  const Interval move = odometry_of(sim.scene, 1);
  {
    SetObserver obs(sim.scene, one_thread());
    EXPECT_THROW(obs.predict(move, Interval(0.0)), std::logic_error);
    EXPECT_THROW(obs.update(1), std::logic_error);
    ASSERT_TRUE(obs.init());
    EXPECT_THROW(obs.init(), std::logic_error);
    EXPECT_THROW(obs.update(1), std::logic_error);  // no predict() yet
    EXPECT_THROW(obs.predict(Interval::empty(), Interval(0.0)), InvalidInput);
    EXPECT_THROW(obs.predict(Interval(1.0, detail::kInf), Interval(0.0)), InvalidInput);
    EXPECT_THROW(obs.predict(move, Interval(-5.0)), InvalidInput);
    EXPECT_THROW(obs.predict(move, Interval(std::nan(""))), InvalidInput);
    EXPECT_THROW(obs.predict(move, Interval(0.0, detail::kInf)), InvalidInput);
    EXPECT_THROW(obs.predict(move, Interval::empty()), InvalidInput);
    obs.predict(move, Interval(0.0));
    for (const int stop : {-1, 0, 3, 1000}) EXPECT_THROW(obs.update(stop), InvalidInput) << stop;
    ASSERT_TRUE(obs.update(1));
    obs.predict(odometry_of(sim.scene, 2), Interval(0.0));
    EXPECT_THROW(obs.update(1), InvalidInput);  // not after the current stop
    EXPECT_TRUE(obs.update(2));
  }
  // Scenes the three-beacon engine cannot take, and bad options.
  EXPECT_THROW(SetObserver(Scene{}, one_thread()), InvalidInput);
  std::mt19937_64 rng(1409);
  SiteOptions site;
  site.beacons = 8;
  const SimulatedSite many = simulate_site(site, &rng);
  EXPECT_THROW(SetObserver(many.scene, one_thread()), InvalidInput);
  LocateOptions bad = one_thread();
  bad.epsilon = 0.0;
  EXPECT_THROW(SetObserver(sim.scene, bad), InvalidInput);
}

// A deadline beyond what the clock holds is no deadline (it used to overflow and stop the run
// at once as incomplete).
TEST(SetObserver, AHugeOrInfiniteDeadlineIsNone) {
  const SimulatedScene sim = one_scene(1408, 2);
  LocateOptions o = one_thread();
  o.epsilon = 0.05;
  const LocateResult reference = locate(sim.scene, o);
  ASSERT_NE(reference.status, LocateStatus::kIncomplete);
  for (const double seconds : {1e9, 1e10, 1e300, std::numeric_limits<double>::max(),
                               std::numeric_limits<double>::infinity()}) {
    o.deadline_seconds = seconds;
    const LocateResult r = locate(sim.scene, o);
    EXPECT_EQ(r.status, reference.status) << seconds;
    EXPECT_EQ(r.stats.boxes_evaluated, reference.stats.boxes_evaluated) << seconds;
  }
}

// A scene whose paving at epsilon 0.01 holds millions of boxes: 3600-arcsecond bounds, range to
// 10 km.
Scene millions_of_boxes() {
  SimulatedScene sim = one_scene(1408, 2);
  sim.scene.azimuth_error_arcsec = sim.scene.elevation_error_arcsec = 3600.0;
  sim.scene.range_min = 0.001;
  sim.scene.range_max = 1e4;
  return sim.scene;
}

// The deadline bounds the whole call, not only the pavings: with millions of boxes the
// components and candidates built after the pavings took up to 2.4 times the deadline again.
TEST(SetObserver, ADeadlineBoundsTheWholeCallOnAPavingOfMillionsOfBoxes) {
  const Scene scene = millions_of_boxes();
  LocateOptions o = one_thread();
  o.epsilon = 0.01;
  o.method = PavingMethod::kBisect;
  o.max_boxes = 100'000'000;
  o.deadline_seconds = 0.4;
  const auto start = std::chrono::steady_clock::now();
  const LocateResult r = locate(scene, o);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, LocateStatus::kIncomplete);
  EXPECT_GT(r.stats.boxes_evaluated, 100'000u) << "the pavings ran until the deadline";
  // A margin for a loaded machine; the call took 0.93 s for a 1 s deadline here, 2.5 s before.
  EXPECT_LT(seconds, 2.0 * o.deadline_seconds) << r.stats.boxes_evaluated << " boxes";
}

// A stop requested through LocateOptions::stop ends the run as the deadline does: requested before
// the call, every paving stops at its first look (64 boxes); from another thread, a run that would
// take minutes ends incomplete, with its reason, on either engine.
TEST(SetObserver, AStopRequestEndsTheRunIncompleteWithItsReason) {
  const Scene scene = millions_of_boxes();
  LocateOptions o = one_thread();
  o.epsilon = 0.01;
  o.max_boxes = 100'000'000;
  {
    std::stop_source source;
    source.request_stop();
    o.stop = source.get_token();
    const LocateResult r = locate(scene, o);
    EXPECT_EQ(r.status, LocateStatus::kIncomplete);
    EXPECT_EQ(r.message.rfind("a stop was requested", 0), 0u) << r.message;
    EXPECT_LE(r.stats.boxes_evaluated, 6u * 64u);  // six associations, one look each
  }
  SiteOptions site;  // eight beacons: the many-beacon engine
  site.bound_arcsec = 3600.0;
  std::mt19937_64 rng(1409);
  const Scene many = simulate_site(site, &rng).scene;
  for (const Scene* s : {&scene, &many}) {
    std::stop_source source;
    o.stop = source.get_token();
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      source.request_stop();
    });
    const LocateResult r = locate(*s, o);
    stopper.join();
    EXPECT_EQ(r.status, LocateStatus::kIncomplete);
    EXPECT_NE(r.message.find("a stop was requested"), std::string::npos) << r.message;
  }
}

}  // namespace
}  // namespace setloc
