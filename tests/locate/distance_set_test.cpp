// The distance set of the engine (include/setloc/locate/distance_set.hpp) as a set inversion
// workload: three beacons about 30 m apart seen from about 50 m, ±100", r in [1, 200]³. Its
// separator against the paper's natural inclusion function and HC4, on sampled points and boxes,
// and the pavings of every method.
#include "setloc/locate/distance_set.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "../sivia/sivia_testing.hpp"
#include "setloc/simulation.hpp"
#include "sivia/components.hpp"
#include "sivia/paver.hpp"
#include "sivia/separator.hpp"

namespace setloc::sivia {
namespace {

// One stop from a theodolite at the origin, level and heading +x; errors uniform within ±100".
struct SeenFromOrigin {
  Scene scene;
  std::array<double, 3> truth{};  // the true distances (inside every guaranteed result)
  Box<3> initial = Box<3>::filled(Interval(1.0, 200.0));
};

SeenFromOrigin seen_from_origin(std::uint64_t seed) {
  const std::array<Eigen::Vector3d, 3> beacons = {Eigen::Vector3d(48.0, 3.0, 16.0),
                                                  Eigen::Vector3d(52.0, 17.0, -7.0),
                                                  Eigen::Vector3d(46.0, -14.0, -9.0)};
  std::mt19937_64 rng(seed);
  SeenFromOrigin p;
  p.scene = simulate_stop(beacons, Pose(), 100.0, ErrorDraw::kUniform, &rng);
  for (int k = 0; k < 3; ++k) p.truth[k] = beacons[k].norm();
  return p;
}

// The set of an association (the identity holds the truth).
DistanceSet set_of(const SeenFromOrigin& p, const Association& m = {0, 1, 2},
                   DistanceSet::Projection projection = DistanceSet::Projection::kRingThenExact) {
  return distance_set(p.scene, 0, m, projection);
}

constexpr auto kRing = DistanceSet::Projection::kRing;

PaverOptions options(Mode mode, int threads = 1) {
  PaverOptions o;
  o.mode = mode;
  o.epsilon = 0.1;
  o.threads = threads;
  return o;
}

// Points proven to satisfy the constraints, sampled in the hulls of the components (inflated by
// half a metre) and around the truth.
std::vector<Point<3>> solutions(const DistanceSet& test, const std::vector<Box<3>>& regions,
                                std::mt19937_64& rng, int per_region) {
  std::vector<Point<3>> pts;
  for (Box<3> r : regions) {
    for (int k = 0; k < 3; ++k) r[k] = r[k] + Interval(-0.5, 0.5);
    const auto found = testing::sample_inside(test, r, per_region, rng, 2'000'000);
    pts.insert(pts.end(), found.begin(), found.end());
  }
  return pts;
}

Box<3> around(const std::array<double, 3>& p, double half_width) {
  Box<3> b;
  for (int k = 0; k < 3; ++k) b[k] = Interval(p[k] - half_width, p[k] + half_width);
  return b;
}

class DistanceSetWorkload : public ::testing::Test {
 protected:
  const SeenFromOrigin problem = seen_from_origin(20240601);
  const DistanceSet test = set_of(problem);
  const DistanceSet& projection = test;
  const NaturalDistanceTest natural{test};
  const Hc4<3> hc4 = distance_hc4(test);
};

TEST_F(DistanceSetWorkload, TrueDistancesAreNeverProvenOutside) {
  EXPECT_NE(testing::classify<3>(test, problem.truth), Verdict::kOutside);
  EXPECT_NE(testing::classify<3>(hc4, problem.truth), Verdict::kOutside);
  for (std::uint64_t seed = 1; seed < 50; ++seed) {
    const SeenFromOrigin p = seen_from_origin(seed);
    EXPECT_NE(testing::classify<3>(set_of(p), p.truth), Verdict::kOutside) << seed;
    EXPECT_NE(testing::classify<3>(NaturalDistanceTest(set_of(p)), p.truth), Verdict::kOutside);
  }
}

TEST_F(DistanceSetWorkload, ContractorsKeepEverySampledSolutionOfTheirBox) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const auto pts = testing::sample_inside(test, around(problem.truth, 1.5), 400, rng);
  ASSERT_EQ(pts.size(), 400u);
  std::uniform_real_distribution<double> w(0.0, 3.0);
  int shrunk = 0;
  for (const Point<3>& p : pts) {
    Box<3> b;
    for (int k = 0; k < 3; ++k) b[k] = Interval(p[k] - w(rng), p[k] + w(rng));
    Box<3> a = b, h = b;
    projection.contract(a);
    hc4.contract(h);
    EXPECT_TRUE(a.subset_of(b));
    EXPECT_TRUE(h.subset_of(b));
    EXPECT_TRUE(a.contains(p));
    EXPECT_TRUE(h.contains(p));
    if (a.volume() < 0.9 * b.volume()) ++shrunk;
  }
  EXPECT_GT(shrunk, 100);  // not vacuous: the projection does cut boxes
}

TEST_F(DistanceSetWorkload, TestVerdictsHoldOnSampledPoints) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const auto centres = testing::sample_inside(test, around(problem.truth, 1.5), 500, rng);
  std::uniform_real_distribution<double> small(0.0005, 0.05);
  std::uniform_real_distribution<double> large(0.01, 0.5);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    // Small boxes around solutions (inner verdicts), larger ones anywhere nearby (outer ones).
    const bool near = trial % 2 == 0;
    const Point<3> c = near ? centres[trial / 2 % centres.size()]
                            : testing::uniform_point(around(problem.truth, 2.0), rng);
    Box<3> b;
    for (int k = 0; k < 3; ++k) {
      const double w = near ? small(rng) : large(rng);
      b[k] = Interval(c[k] - w, c[k] + w);
    }
    const Verdict v = test.test(b);
    // The paper's natural inclusion function, with the core's operators: never the opposite.
    const Verdict slow = natural.test(b);
    EXPECT_FALSE((v == Verdict::kInside && slow == Verdict::kOutside) ||
                 (v == Verdict::kOutside && slow == Verdict::kInside));
    if (v == Verdict::kUnknown) continue;
    (v == Verdict::kInside ? inside : outside)++;
    for (int s = 0; s < 20; ++s) {
      const Verdict pv = testing::classify<3>(test, testing::uniform_point(b, rng));
      EXPECT_NE(pv, v == Verdict::kInside ? Verdict::kOutside : Verdict::kInside);
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

TEST_F(DistanceSetWorkload, EveryModeCoversTheTruthAndSampledSolutions) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Paving<3> bisect = pave(test, problem.initial, options(Mode::kBisect));
  const Paving<3> contract = pave(test, projection, problem.initial, options(Mode::kContract));
  const Paving<3> hc4_paving = pave(test, hc4, problem.initial, options(Mode::kContract));
  std::vector<Component<3>> comps;
  connected_components(bisect, &comps);
  std::vector<Box<3>> regions = {around(problem.truth, 0.5)};
  for (const Component<3>& c : comps) regions.push_back(c.hull);
  const auto pts = solutions(test, regions, rng, 300);
  ASSERT_GT(pts.size(), 300u);
  for (const Paving<3>* p : {&bisect, &contract, &hc4_paving}) {
    EXPECT_TRUE(p->complete());
    EXPECT_TRUE(contains(p->inner, problem.truth) || contains(p->boundary, problem.truth));
    EXPECT_EQ(testing::uncovered(*p, pts), 0);
  }
}

// Contracting only wide boxes (the default, 4 epsilons), every box, or none: the same guarantee
// and the same components; contracting fewer boxes costs more evaluations, none costs bisect's.
TEST_F(DistanceSetWorkload, EveryContractionThresholdCoversTheSolutionsWithTheSameComponents) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Paving<3> bisect = pave(test, problem.initial, options(Mode::kBisect));
  std::vector<Component<3>> reference;
  const int count = connected_components(bisect, &reference);
  std::vector<Box<3>> regions = {around(problem.truth, 0.5)};
  for (const Component<3>& c : reference) regions.push_back(c.hull);
  const auto pts = solutions(test, regions, rng, 300);
  std::uint64_t previous = 0;
  for (const double wider_than : {0.0, 1.0, 4.0, 16.0, 1e9}) {
    PaverOptions o = options(Mode::kContract);
    o.contract_wider_than = wider_than;
    const Paving<3> p = pave(test, projection, problem.initial, o);
    EXPECT_TRUE(p.complete()) << wider_than;
    EXPECT_EQ(testing::uncovered(p, pts), 0) << wider_than;
    std::vector<Component<3>> comps;
    EXPECT_EQ(connected_components(p, &comps), count) << wider_than;
    EXPECT_GE(p.stats.boxes_evaluated, previous) << wider_than;
    previous = p.stats.boxes_evaluated;
  }
  EXPECT_EQ(previous, bisect.stats.boxes_evaluated);  // contracting nothing is bisecting
}

TEST_F(DistanceSetWorkload, ContractAndBisectModesGiveTheSameComponentCount) {
  const Paving<3> bisect = pave(test, problem.initial, options(Mode::kBisect));
  const Paving<3> contract = pave(test, projection, problem.initial, options(Mode::kContract));
  const Paving<3> hc4_paving = pave(test, hc4, problem.initial, options(Mode::kContract));
  std::vector<Component<3>> a, b, c;
  const int na = connected_components(bisect, &a);
  const int nb = connected_components(contract, &b);
  const int nc = connected_components(hc4_paving, &c);
  EXPECT_GE(na, 2);
  EXPECT_EQ(na, nb);
  EXPECT_EQ(na, nc);
  EXPECT_LT(contract.stats.boxes_evaluated, bisect.stats.boxes_evaluated);
  // Every contract-mode component lies in the bisect component at the same place.
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_TRUE(b[i].hull.subset_of(a[i].hull));
  }
}

TEST_F(DistanceSetWorkload, PavingIsTheSameForOneTwoAndFourThreads) {
  const Paving<3> one = pave(test, projection, problem.initial, options(Mode::kContract, 1));
  for (int threads : {2, 4}) {
    const Paving<3> many =
        pave(test, projection, problem.initial, options(Mode::kContract, threads));
    ASSERT_EQ(many.inner.size(), one.inner.size());
    ASSERT_EQ(many.boundary.size(), one.boundary.size());
    for (std::size_t i = 0; i < one.boundary.size(); ++i) {
      EXPECT_EQ(many.boundary[i].cell, one.boundary[i].cell);
      EXPECT_EQ(many.boundary[i].box, one.boundary[i].box);
    }
    for (std::size_t i = 0; i < one.inner.size(); ++i) {
      EXPECT_EQ(many.inner[i].box, one.inner[i].box);
    }
    EXPECT_EQ(many.stats.boxes_evaluated, one.stats.boxes_evaluated);
  }
}

// With the ring alone, separate() is contract() then the test, box by box: the same contracted
// box and verdict, on boxes of every size around the solutions (where pairs hold the whole box,
// or are cut) and anywhere in the initial box, for the true association and a wrong one. With the
// exact step (the engine's) too: the same verdict, and the same box unless it is proven outside.
TEST_F(DistanceSetWorkload, SeparatorGivesTheContractorsBoxAndTheTestsVerdict) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  std::array<int, 3> verdicts{};  // by Verdict
  int exact_cut = 0;              // boxes the exact step shrank beyond the ring's
  for (const Association association : {Association{0, 1, 2}, Association{1, 0, 2}}) {
    const SeenFromOrigin p = seen_from_origin(7);
    const DistanceSet t = set_of(p, association, kRing);
    const DistanceSet& c = t;
    const DistanceSet engine = set_of(p, association);
    // Centres near the solution set: the boxes of a coarse paving of it.
    const Paving<3> near = pave(t, c, p.initial, options(Mode::kContract));
    ASSERT_GT(near.size(), 10u);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int n = 0; n < 20000; ++n) {
      Point<3> centre;
      if (n % 4 == 0) {
        for (int k = 0; k < 3; ++k) centre[k] = 1.0 + 199.0 * unit(rng);
      } else {
        const Box<3>& b = near.box(static_cast<std::uint32_t>(rng() % near.size())).box;
        centre = testing::uniform_point(b, rng);
      }
      const double half = std::pow(10.0, -3.0 + 4.0 * unit(rng));  // 1 mm to 10 m
      Box<3> b;
      for (int k = 0; k < 3; ++k) {
        b[k] = intersect(Interval(centre[k] - half * unit(rng), centre[k] + half * unit(rng)),
                         p.initial[k]);
      }
      Box<3> separated = b, contracted = b;
      const Verdict v = c.separate(separated);
      c.contract(contracted);
      const Verdict w = contracted.is_empty() ? Verdict::kOutside : t.test(contracted);
      ASSERT_EQ(v, w) << n;
      if (v != Verdict::kOutside) {
        ASSERT_EQ(separated, contracted) << n;
      }
      ++verdicts[static_cast<int>(v)];
      Box<3> e_separated = b, e_contracted = b;
      const Verdict ev = engine.separate(e_separated);
      engine.contract(e_contracted);
      const Verdict ew = e_contracted.is_empty() ? Verdict::kOutside : engine.test(e_contracted);
      ASSERT_TRUE(e_separated.subset_of(separated)) << n;
      ASSERT_EQ(ev, ew) << n;
      if (ev != Verdict::kOutside) {
        ASSERT_EQ(e_separated, e_contracted) << n;
      }
      if (v == Verdict::kUnknown && !(e_separated == separated)) ++exact_cut;
    }
  }
  EXPECT_GT(exact_cut, 500) << "the exact step cuts what the ring leaves";
  // Not vacuous: every verdict occurs.
  EXPECT_GT(verdicts[static_cast<int>(Verdict::kInside)], 500);
  EXPECT_GT(verdicts[static_cast<int>(Verdict::kOutside)], 500);
  EXPECT_GT(verdicts[static_cast<int>(Verdict::kUnknown)], 500);
}

TEST_F(DistanceSetWorkload, SeparatedPavingIsTheContractModesOnAnyThreadCount) {
  for (std::uint64_t seed : {20240601u, 11u, 12u}) {
    const SeenFromOrigin p = seen_from_origin(seed);
    const DistanceSet t = set_of(p, {0, 1, 2}, kRing);
    const DistanceSet& c = t;
    const Paving<3> contract = pave(t, c, p.initial, options(Mode::kContract, 1));
    for (int threads : {1, 2}) {
      const Paving<3> separated = pave_separated(c, p.initial, options(Mode::kBisect, threads));
      ASSERT_EQ(separated.inner.size(), contract.inner.size()) << seed;
      ASSERT_EQ(separated.boundary.size(), contract.boundary.size()) << seed;
      for (std::size_t i = 0; i < contract.boundary.size(); ++i) {
        EXPECT_EQ(separated.boundary[i].cell, contract.boundary[i].cell);
        EXPECT_EQ(separated.boundary[i].box, contract.boundary[i].box);
      }
      for (std::size_t i = 0; i < contract.inner.size(); ++i)
        EXPECT_EQ(separated.inner[i].box, contract.inner[i].box);
      EXPECT_EQ(separated.stats.boxes_evaluated, contract.stats.boxes_evaluated);
      EXPECT_TRUE(contains(separated.boundary, p.truth) || contains(separated.inner, p.truth));
    }
  }
}

}  // namespace
}  // namespace setloc::sivia
