// The guarantee of `locate` on seeded random scenes: the truth is always in a
// candidate of its association, with errors anywhere in the bounds.
#include "setloc/locate/locate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/simulation.hpp"
#include "sivia/paver.hpp"

namespace setloc {
namespace {

using testing::scaled;

// Index of a candidate of the true association holding the true r, or -1.
int covering_candidate(const StopResult& stop, const Association& m, const Eigen::Vector3d& r) {
  for (std::size_t i = 0; i < stop.candidates.size(); ++i) {
    if (stop.candidates[i].association == m && stop.candidates[i].contains(r))
      return static_cast<int>(i);
  }
  return -1;
}

struct Tally {
  int scenes = 0, missed = 0, uncovered_roots = 0, incomplete = 0;
};

Tally run_single_stop(std::uint64_t seed, int scenes, ErrorDraw how, PavingMethod method) {
  std::mt19937_64 rng(seed);
  SimulationOptions o;
  o.angle_errors = how;
  LocateOptions lo;
  lo.keep_boxes = true;
  lo.threads = 1;
  lo.method = method;
  Tally t;
  for (int i = 0; i < scenes; ++i) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const LocateResult r = locate(sim.scene, lo);
    ++t.scenes;
    if (r.status == LocateStatus::kIncomplete) ++t.incomplete;
    if (covering_candidate(r.stops[0], sim.association[0], sim.r[0]) < 0) ++t.missed;
    t.uncovered_roots += static_cast<int>(r.stats.uncovered_roots);
  }
  return t;
}

TEST(Locate, TrueDistancesLieInACandidateOfTheTrueAssociationOnTenThousandScenes) {
  const Tally t = run_single_stop(1, scaled(10000), ErrorDraw::kUniform, PavingMethod::kContract);
  EXPECT_EQ(t.missed, 0) << "of " << t.scenes;
  EXPECT_EQ(t.uncovered_roots, 0);
  EXPECT_EQ(t.incomplete, 0);
}

TEST(Locate, ErrorsExactlyAtTheBoundsAreStillCovered) {
  const Tally t = run_single_stop(2, scaled(3000), ErrorDraw::kAtBound, PavingMethod::kContract);
  EXPECT_EQ(t.missed, 0) << "of " << t.scenes;
  EXPECT_EQ(t.uncovered_roots, 0);
}

TEST(Locate, EverySignPatternOfErrorsAtTheBoundsIsCovered) {
  // The six angle errors of a stop at +-bound in all 2^6 patterns.
  std::mt19937_64 rng(3);
  SimulationOptions o;
  o.angle_errors = ErrorDraw::kZero;
  LocateOptions lo;
  lo.keep_boxes = true;
  lo.threads = 1;
  int missed = 0, runs = 0;
  for (int scene = 0; scene < scaled(40); ++scene) {
    const SimulatedScene exact = simulate_scene(o, &rng);
    for (int pattern = 0; pattern < 64; ++pattern) {
      Scene s = exact.scene;
      for (int m = 0; m < 3; ++m) {
        s.stops[0].measurements[m].azimuth_deg +=
            ((pattern >> (2 * m)) & 1 ? 1 : -1) * s.azimuth_error_arcsec / 3600.0;
        s.stops[0].measurements[m].elevation_deg +=
            ((pattern >> (2 * m + 1)) & 1 ? 1 : -1) * s.elevation_error_arcsec / 3600.0;
      }
      const LocateResult r = locate(s, lo);
      ++runs;
      if (covering_candidate(r.stops[0], exact.association[0], exact.r[0]) < 0) ++missed;
    }
  }
  EXPECT_EQ(missed, 0) << "of " << runs;
}

// Candidate::contains reads the boxes when they were kept and the hull otherwise: the same
// candidate holds the truth either way, and a point of the hull between boxes only by the hull.
TEST(Locate, CandidateContainsUsesItsBoxesOrElseItsHull) {
  std::mt19937_64 rng(20261213);
  SimulationOptions o;
  LocateOptions with_boxes, hull_only;
  with_boxes.keep_boxes = true;
  with_boxes.threads = hull_only.threads = 1;
  int outside_boxes = 0;
  for (int i = 0; i < scaled(50); ++i) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const LocateResult a = locate(sim.scene, with_boxes);
    const LocateResult b = locate(sim.scene, hull_only);
    ASSERT_EQ(a.stops[0].candidates.size(), b.stops[0].candidates.size());
    const int ia = covering_candidate(a.stops[0], sim.association[0], sim.r[0]);
    ASSERT_GE(ia, 0) << "scene " << i;
    EXPECT_TRUE(b.stops[0].candidates[ia].box_list.empty());
    EXPECT_TRUE(b.stops[0].candidates[ia].contains(sim.r[0])) << "scene " << i;
    // Corners of the hull: inside the hull, often outside every box.
    const Candidate& c = a.stops[0].candidates[ia];
    const Candidate& h = b.stops[0].candidates[ia];
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p(corner & 1 ? c.r_hull[0].hi() : c.r_hull[0].lo(),
                              corner & 2 ? c.r_hull[1].hi() : c.r_hull[1].lo(),
                              corner & 4 ? c.r_hull[2].hi() : c.r_hull[2].lo());
      EXPECT_TRUE(h.contains(p));
      if (!c.contains(p)) ++outside_boxes;
    }
  }
  EXPECT_GT(outside_boxes, 0);  // the box test is not the hull test
}

TEST(Locate, PlainBisectionCoversTheTruthToo) {
  const Tally t = run_single_stop(4, scaled(100), ErrorDraw::kUniform, PavingMethod::kBisect);
  EXPECT_EQ(t.missed, 0) << "of " << t.scenes;
  EXPECT_EQ(t.uncovered_roots, 0);
}

TEST(Locate, ExactAnglesGiveTheTrueCandidatePoseWithin1e6) {
  std::mt19937_64 rng(5);
  SimulationOptions o;
  o.angle_errors = ErrorDraw::kZero;
  o.sensor_in_vehicle.translation = {0.5, 0.0, 1.5};
  o.sensor_in_vehicle.rpy_deg = {0.0, 0.0, -20.0};
  LocateOptions lo;
  lo.keep_boxes = true;
  lo.threads = 1;
  int checked = 0;
  for (int i = 0; i < scaled(2000); ++i) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const LocateResult r = locate(sim.scene, lo);
    const int c = covering_candidate(r.stops[0], sim.association[0], sim.r[0]);
    ASSERT_GE(c, 0);
    const Candidate& cand = r.stops[0].candidates[c];
    ASSERT_TRUE(cand.world_T_vehicle.has_value());
    // Only a component proven to hold one solution has "the" pose: near the
    // danger cylinder two roots can share a component, and Newton may pick either.
    if (cand.uniqueness != Uniqueness::kProven) continue;
    ASSERT_TRUE(cand.newton_converged);
    ++checked;
    const Pose& truth = sim.world_T_vehicle[0];
    const Pose& pose = *cand.world_T_vehicle;
    EXPECT_LT((pose.translation() - truth.translation()).norm(), 1e-6);
    EXPECT_LT(Eigen::AngleAxisd(pose.rotation().transpose() * truth.rotation()).angle(), 1e-6);
    EXPECT_LT((cand.r - sim.r[0]).norm(), 1e-6);
  }
  // Components near the danger cylinder stay unproven (about 1 in 5 here).
  EXPECT_GT(checked, scaled(2000) * 75 / 100);
}

TEST(Locate, CandidatesCarryProofsAndEnclosures) {
  std::mt19937_64 rng(6);
  LocateOptions lo;
  lo.keep_boxes = true;
  lo.threads = 1;
  int proven = 0, candidates = 0, enclosure_misses = 0, islands = 0;
  for (int i = 0; i < scaled(500); ++i) {
    const SimulatedScene sim = simulate_scene({}, &rng);
    const LocateResult r = locate(sim.scene, lo);
    const int c = covering_candidate(r.stops[0], sim.association[0], sim.r[0]);
    ASSERT_GE(c, 0);
    EXPECT_NE(r.stops[0].candidates[c].uniqueness, Uniqueness::kNoSolution) << "it holds the truth";
    const PoseEnclosure& e = r.stops[0].candidates[c].enclosure;
    for (int k = 0; k < 3; ++k) {
      if (!e.position[k].contains(sim.world_T_vehicle[0].translation()[k])) ++enclosure_misses;
    }
    for (const Candidate& cand : r.stops[0].candidates) {
      ++candidates;
      if (cand.uniqueness == Uniqueness::kProven) ++proven;
      // Islands of undetermined boxes without any solution are kept (the
      // guarantee) but flagged: no P3P root, and proven empty.
      if (cand.uniqueness == Uniqueness::kNoSolution) {
        ++islands;
        EXPECT_FALSE(cand.holds_root);
      }
    }
  }
  EXPECT_EQ(enclosure_misses, 0);
  EXPECT_GT(proven, candidates * 8 / 10) << "most candidates are single hypotheses, proven";
  RecordProperty("candidates", candidates);
  RecordProperty("proven", proven);
  RecordProperty("islands", islands);
  std::printf("candidates %d proven %d islands %d\n", candidates, proven, islands);
}

TEST(Locate, ResultsAreIdenticalForOneAndTwoThreads) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < scaled(50); ++i) {
    const SimulatedScene sim = simulate_scene({}, &rng);
    LocateOptions one, two;
    one.threads = 1;
    two.threads = 2;
    one.keep_boxes = two.keep_boxes = true;
    const LocateResult a = locate(sim.scene, one), b = locate(sim.scene, two);
    ASSERT_EQ(a.stops[0].candidates.size(), b.stops[0].candidates.size());
    EXPECT_EQ(a.stats.boxes_evaluated, b.stats.boxes_evaluated);
    for (std::size_t c = 0; c < a.stops[0].candidates.size(); ++c) {
      const auto& x = a.stops[0].candidates[c];
      const auto& y = b.stops[0].candidates[c];
      EXPECT_EQ(x.association, y.association);
      ASSERT_EQ(x.box_list.size(), y.box_list.size());
      for (std::size_t k = 0; k < x.box_list.size(); ++k)
        EXPECT_TRUE(x.box_list[k] == y.box_list[k]);
    }
  }
}

#if defined(__SSE2__)
// A caller whose thread flushes subnormals (FTZ/DAZ, as a -ffast-math library loaded in the
// process leaves it) gets the result of a clean thread, and its settings back (A3).
TEST(Locate, ACallerThatFlushesSubnormalsGetsTheCleanResultAndItsSettingsBack) {
  std::mt19937_64 rng(11);
  constexpr unsigned kFlush = (1u << 15) | (1u << 6);
  for (int i = 0; i < scaled(20); ++i) {
    const SimulatedScene sim = simulate_scene({}, &rng);
    LocateOptions o;
    o.threads = 1 + i % 2;
    o.keep_boxes = true;
    const LocateResult clean = locate(sim.scene, o);
    const unsigned before = _mm_getcsr();
    _mm_setcsr(before | kFlush);
    const LocateResult flushed = locate(sim.scene, o);
    const unsigned after = _mm_getcsr();
    _mm_setcsr(before);
    constexpr unsigned kExceptionFlags = 0x3f;  // sticky, raised by the computation itself
    EXPECT_EQ(after & ~kExceptionFlags, (before | kFlush) & ~kExceptionFlags)
        << "the caller's settings were not put back";
    ASSERT_EQ(clean.stops.size(), flushed.stops.size());
    EXPECT_EQ(clean.stats.boxes_evaluated, flushed.stats.boxes_evaluated);
    for (std::size_t s = 0; s < clean.stops.size(); ++s) {
      ASSERT_EQ(clean.stops[s].candidates.size(), flushed.stops[s].candidates.size());
      for (std::size_t c = 0; c < clean.stops[s].candidates.size(); ++c) {
        const auto& x = clean.stops[s].candidates[c];
        const auto& y = flushed.stops[s].candidates[c];
        EXPECT_EQ(x.association, y.association);
        ASSERT_EQ(x.box_list.size(), y.box_list.size());
        for (std::size_t k = 0; k < x.box_list.size(); ++k)
          EXPECT_TRUE(x.box_list[k] == y.box_list[k]);
      }
    }
  }
}
#endif

TEST(Locate, ABoxLimitGivesAnIncompleteButGuaranteedResult) {
  std::mt19937_64 rng(8);
  const SimulatedScene sim = simulate_scene({}, &rng);
  LocateOptions lo;
  lo.keep_boxes = true;
  lo.epsilon = 1e-4;
  lo.max_boxes = 2000;
  const LocateResult r = locate(sim.scene, lo);
  EXPECT_EQ(r.status, LocateStatus::kIncomplete);
  EXPECT_FALSE(r.message.empty());
  EXPECT_LE(r.stats.boxes_evaluated, 2000u + 600u);
}

TEST(Locate, BadScenesAndOptionsAreRejectedWithTheirPlace) {
  std::mt19937_64 rng(9);
  SimulatedScene sim = simulate_scene({}, &rng);
  Scene s = sim.scene;
  s.beacons[2] = s.beacons[0] + 2.0 * (s.beacons[1] - s.beacons[0]);  // collinear
  try {
    locate(s);
    FAIL() << "collinear beacons accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.where(), "beacons");
  }
  s = sim.scene;
  s.range_min = 5.0, s.range_max = 2.0;
  EXPECT_THROW(locate(s), InvalidInput);
  LocateOptions lo;
  lo.epsilon = 0.0;
  EXPECT_THROW(locate(sim.scene, lo), InvalidInput);
  // More threads than sivia::kMaxThreads: refused, not a crash in the task arena.
  lo = LocateOptions();
  lo.threads = 10'000'000;
  EXPECT_THROW(locate(sim.scene, lo), InvalidInput);
  lo.threads = sivia::kMaxThreads + 1;
  EXPECT_THROW(locate(sim.scene, lo), InvalidInput);
}

TEST(Locate, ASensorOnTheDangerCylinderGivesAStatusNotNaN) {
  // The danger cylinder: the vertical cylinder through the three beacons
  // (beacons at equal height), where the Jacobian of g is singular.
  Scene s;
  s.beacons = {Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(30, 0, 2), Eigen::Vector3d(0, 30, 2)};
  const Eigen::Vector3d centre(15, 15, 0);
  const double radius = std::sqrt(2.0) * 15.0;
  const Eigen::Vector3d sensor = centre +
                                 radius * Eigen::Vector3d(std::cos(2.0), std::sin(2.0), 0.0) +
                                 Eigen::Vector3d(0, 0, 1.0);
  Stop st;
  st.measurements.resize(3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d p = s.beacons[k] - sensor;
    st.measurements[k] = {std::atan2(p.y(), p.x()) * 180 / M_PI,
                          std::atan2(p.z(), std::hypot(p.x(), p.y())) * 180 / M_PI};
  }
  s.stops.push_back(st);
  LocateOptions lo;
  lo.keep_boxes = true;
  const LocateResult r = locate(s, lo);
  EXPECT_NE(r.status, LocateStatus::kEmpty);
  Eigen::Vector3d truth;
  for (int k = 0; k < 3; ++k) truth[k] = (s.beacons[k] - sensor).norm();
  EXPECT_GE(covering_candidate(r.stops[0], {0, 1, 2}, truth), 0);
  for (const auto& c : r.stops[0].candidates) {
    ASSERT_TRUE(c.world_T_vehicle.has_value());
    EXPECT_TRUE(c.world_T_vehicle->translation().allFinite());
    EXPECT_TRUE(c.world_T_vehicle->rotation().allFinite());
  }
}

}  // namespace
}  // namespace setloc

namespace setloc {
namespace {

TEST(LocatePlanar, SensorLevelWithTheBeaconsIsFlaggedCoveredAndFixedByGgt) {
  std::mt19937_64 rng(21);
  SimulationOptions o;
  o.beacon_max_height = 0.0;  // beacons and sensor all at height 0, level
  o.sensor_min_height = o.sensor_max_height = 0.0;
  o.max_tilt_deg = 0.0;
  LocateOptions lo;
  lo.keep_boxes = true;
  lo.threads = 1;
  int planar = 0, good_fix = 0, inconsistent = 0;
  const int n = testing::scaled(300);
  for (int i = 0; i < n; ++i) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const LocateResult r = locate(sim.scene, lo);
    ASSERT_NE(r.status, LocateStatus::kIncomplete);
    EXPECT_TRUE(testing::covered(r.stops[0], sim.association[0], sim.r[0])) << "scene " << i;
    if (!r.stops[0].planar) continue;
    ++planar;
    ASSERT_EQ(r.stops[0].planar_fixes.size(), 6u);
    for (const PlanarFix& f : r.stops[0].planar_fixes) {
      EXPECT_TRUE(f.ok || !f.consistent);
      if (f.ok && !f.consistent) ++inconsistent;
      if (f.association != sim.association[0] || !f.ok) continue;
      EXPECT_TRUE(f.world_T_vehicle.translation().allFinite());
      if ((f.world_T_vehicle.translation() - sim.world_T_vehicle[0].translation()).norm() < 0.5) {
        ++good_fix;
        EXPECT_TRUE(f.consistent) << "scene " << i;  // the truth sees every beacon where measured
      }
    }
  }
  // Wrong associations: a fix on the circles that sees a beacon half a turn off.
  EXPECT_GT(inconsistent, n) << "of " << 6 * n << " fixes";
  EXPECT_EQ(planar, n) << "every elevation is within its bound of zero";
  EXPECT_GT(good_fix, n * 9 / 10) << "the GGT fix of the true association is near the truth";
}

TEST(LocatePlanar, RaisedSensorIsNotPlanar) {
  std::mt19937_64 rng(22);
  SimulationOptions o;
  o.beacon_max_height = 0.0;
  o.sensor_min_height = o.sensor_max_height = 2.0;
  LocateOptions lo;
  lo.threads = 1;
  for (int i = 0; i < 50; ++i) {
    const LocateResult r = locate(simulate_scene(o, &rng).scene, lo);
    EXPECT_FALSE(r.stops[0].planar);
  }
}

// A beacon almost overhead, measured past the zenith by less than the elevation bound: the true
// elevation (below 90) is within the bound of the measurement, so the scene is taken (it was
// refused as beyond [-90, 90]) and the truth is in a candidate; past it by more than the bound, no
// elevation is within the bound, and the scene is refused.
TEST(Locate, AnElevationPastTheZenithByLessThanItsBoundIsTakenAndHoldsTheTruth) {
  Scene s;
  s.beacons = {Eigen::Vector3d(0.002, 0.001, 12.0), Eigen::Vector3d(20.0, 3.0, 1.0),
               Eigen::Vector3d(4.0, 25.0, 0.5)};
  s.azimuth_error_arcsec = s.elevation_error_arcsec = 100.0;
  Stop st;
  Eigen::Vector3d r;
  for (int k = 0; k < 3; ++k) {
    st.measurements.push_back(direction_of(s.beacons[k]));  // the sensor at the origin, level
    r[k] = s.beacons[k].norm();
  }
  const double true_elevation = st.measurements[0].elevation_deg;
  ASSERT_GT(true_elevation, 89.98);
  ASSERT_LT(true_elevation, 90.0);
  for (const double error_arcsec : {-99.99, 50.0, 99.0, 99.99}) {
    Scene t = s;
    t.stops = {st};
    t.stops[0].measurements[0].elevation_deg = true_elevation + error_arcsec / 3600.0;
    if (error_arcsec > 0.0) {
      ASSERT_GT(t.stops[0].measurements[0].elevation_deg, 90.0);
    }
    const LocateResult res = locate(t);
    ASSERT_FALSE(res.stops.empty()) << error_arcsec;
    EXPECT_TRUE(testing::covered(res.stops[0], {0, 1, 2}, r)) << error_arcsec;
  }
  Scene t = s;
  t.stops = {st};
  t.stops[0].measurements[0].elevation_deg = 90.0 + 101.0 / 3600.0;
  try {
    validate(t);
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("stops[0].measurements[0].elevation_deg: must be within "
                                         "[-90, 90], or beyond it by at most the elevation bound"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace setloc
