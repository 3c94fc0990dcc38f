#include "sivia/paver.hpp"

#include <gtest/gtest.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "setloc/fp_environment.hpp"
#include "sivia/components.hpp"
#include "sivia/hc4.hpp"
#include "sivia_testing.hpp"

namespace setloc::sivia {
namespace {

using testing::PointIndex;
using testing::sample_inside;
using testing::uncovered;

const Box<3> kCube = Box<3>::filled(Interval(-3.0, 3.0));
const double kShellVolume = 4.0 / 3.0 * M_PI * (8.0 - 1.0);

PaverOptions options(Mode mode, double epsilon, int threads = 1) {
  PaverOptions o;
  o.mode = mode;
  o.epsilon = epsilon;
  o.threads = threads;
  return o;
}

template <int N>
void expect_same_paving(const Paving<N>& a, const Paving<N>& b) {
  auto same = [](const std::vector<PavingBox<N>>& x, const std::vector<PavingBox<N>>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(x[i].cell == y[i].cell)) return false;
      for (int k = 0; k < N; ++k)  // bit for bit
        if (x[i].box[k].lo() != y[i].box[k].lo() || x[i].box[k].hi() != y[i].box[k].hi())
          return false;
    }
    return true;
  };
  EXPECT_TRUE(same(a.inner, b.inner));
  EXPECT_TRUE(same(a.boundary, b.boundary));
  EXPECT_TRUE(same(a.outside, b.outside));
  EXPECT_EQ(a.stats.boxes_evaluated, b.stats.boxes_evaluated);
  EXPECT_EQ(a.stats.bisections, b.stats.bisections);
  EXPECT_EQ(a.stats.max_depth, b.stats.max_depth);
}

class ShellPaving : public ::testing::TestWithParam<Mode> {};

TEST_P(ShellPaving, CoversEverySampledPointOfTheShell) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> p = pave(shell, shell, kCube, options(GetParam(), 0.1));
  ASSERT_TRUE(p.complete());
  const auto pts = sample_inside(shell, kCube, 5000, rng);
  ASSERT_EQ(pts.size(), 5000u);
  EXPECT_EQ(uncovered(p, pts), 0);
}

TEST_P(ShellPaving, PutsOnlyPointsOfTheShellInInnerBoxes) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> p = pave(shell, shell, kCube, options(GetParam(), 0.1));
  ASSERT_GT(p.inner.size(), 100u);
  int checked = 0;
  for (const PavingBox<3>& b : p.inner) {
    for (int s = 0; s < 20; ++s) {
      Point<3> q = testing::uniform_point(b.box, rng);
      if (s < 8)  // the corners first
        for (int k = 0; k < 3; ++k) q[k] = (s >> k) & 1 ? b.box[k].hi() : b.box[k].lo();
      EXPECT_NE(testing::classify<3>(shell, q), Verdict::kOutside);
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000);
  // No point sampled outside the shell is in an inner box.
  const PointIndex<3> inner(kCube, p.inner);
  for (int s = 0; s < 20000; ++s) {
    const Point<3> q = testing::uniform_point(kCube, rng);
    if (testing::classify<3>(shell, q) == Verdict::kOutside) {
      EXPECT_FALSE(inner.contains(q));
    }
  }
}

TEST_P(ShellPaving, BracketsTheShellsVolume) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> p = pave(shell, shell, kCube, options(GetParam(), 0.1));
  const double inner = volume(p.inner);
  const double outer = inner + volume(p.boundary);
  EXPECT_LT(inner, kShellVolume);
  EXPECT_GT(outer, kShellVolume);
  EXPECT_GT(inner, 0.7 * kShellVolume);
  EXPECT_LT(outer, 1.3 * kShellVolume);
}

TEST_P(ShellPaving, KeepsBoundaryCellsAtMostEpsilonWideAndBoxesInsideTheirCells) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> p = pave(shell, shell, kCube, options(GetParam(), 0.15));
  for (const PavingBox<3>& b : p.boundary) {
    const Box<3> cell = p.lattice.box(b.cell);
    EXPECT_LE(cell.width(), 0.15);
    EXPECT_TRUE(b.box.subset_of(cell));
  }
  for (const PavingBox<3>& b : p.inner) {
    EXPECT_TRUE(b.box.subset_of(p.lattice.box(b.cell)));
  }
  EXPECT_EQ(p.stats.resolution_limited, 0u);
}

TEST_P(ShellPaving, IsOneComponent) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> p = pave(shell, shell, kCube, options(GetParam(), 0.2));
  std::vector<Component<3>> comps;
  EXPECT_EQ(connected_components(p, &comps), 1);
  ASSERT_EQ(comps.size(), 1u);
  EXPECT_EQ(comps[0].count, p.size());
  EXPECT_EQ(comps[0].inner_count, p.inner.size());
  EXPECT_NEAR(comps[0].volume, volume(p.inner) + volume(p.boundary), 1e-9);
}

TEST_P(ShellPaving, IsTheSameForOneTwoAndFourThreads) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> one = pave(shell, shell, kCube, options(GetParam(), 0.1, 1));
  const Paving<3> two = pave(shell, shell, kCube, options(GetParam(), 0.1, 2));
  const Paving<3> four = pave(shell, shell, kCube, options(GetParam(), 0.1, 4));
  // As many as asked for, up to the cores TBB offers.
  const int cores = tbb::info::default_concurrency();
  EXPECT_EQ(two.stats.threads, std::min(2, cores));
  EXPECT_EQ(four.stats.threads, std::min(4, cores));
  if (cores > 1) {
    EXPECT_GT(two.stats.tasks, 1u);  // the work was shared out
    EXPECT_GT(four.stats.tasks, 1u);
  }
  expect_same_paving(one, two);
  expect_same_paving(one, four);
  // The common order is the canonical one: depth first in the bisection tree.
  for (const auto* list : {&one.inner, &one.boundary}) {
    for (std::size_t i = 1; i < list->size(); ++i) {
      ASSERT_LT(one.lattice.key((*list)[i - 1].cell), one.lattice.key((*list)[i].cell));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BisectAndContract, ShellPaving,
                         ::testing::Values(Mode::kBisect, Mode::kContract), [](const auto& info) {
                           return info.param == Mode::kBisect ? "Bisect" : "Contract";
                         });

TEST(Paver, ContractionNeedsFewerBoxesThanBisectionForTheSameShell) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> b = pave(shell, shell, kCube, options(Mode::kBisect, 0.1));
  const Paving<3> c = pave(shell, shell, kCube, options(Mode::kContract, 0.1));
  EXPECT_LT(c.stats.boxes_evaluated, b.stats.boxes_evaluated);
  EXPECT_LE(c.size(), b.size());
}

TEST(Paver, CrossingRingsGiveTwoComponentsInBothModes) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<2> rings = testing::crossing_rings();
  const Box<2> x0 = Box<2>::filled(Interval(-4.0, 4.0));
  for (Mode mode : {Mode::kBisect, Mode::kContract}) {
    const Paving<2> p = pave(rings, rings, x0, options(mode, 0.02));
    std::vector<Component<2>> comps;
    EXPECT_EQ(connected_components(p, &comps), 2);
    for (const Component<2>& c : comps) {
      EXPECT_GT(c.inner_count, 0u);
    }
    // One above the axis, one below.
    ASSERT_EQ(comps.size(), 2u);
    const bool split = (comps[0].hull[1].hi() < 0.0 && comps[1].hull[1].lo() > 0.0) ||
                       (comps[1].hull[1].hi() < 0.0 && comps[0].hull[1].lo() > 0.0);
    EXPECT_TRUE(split);
    const auto pts = sample_inside(rings, x0, 3000, rng);
    EXPECT_EQ(uncovered(p, pts), 0);
  }
}

TEST(Paver, SeparatedBlobsGiveOneComponentEachInBothModes) {
  const std::vector<Point<3>> centres = {
      {-2.0, -2.0, -2.0}, {2.0, -2.0, 0.0}, {0.0, 2.0, 2.0}, {-2.0, 2.0, -1.0}, {1.5, 0.5, -2.0}};
  const testing::BallUnion<3> blobs(centres, 0.6);
  for (Mode mode : {Mode::kBisect, Mode::kContract}) {
    const Paving<3> p = pave(blobs, blobs, kCube, options(mode, 0.1));
    std::vector<Component<3>> comps;
    EXPECT_EQ(connected_components(p, &comps), 5);
    for (const Component<3>& c : comps) {
      int holding = 0;
      for (const Point<3>& centre : centres) holding += c.hull.contains(centre) ? 1 : 0;
      EXPECT_EQ(holding, 1);
    }
  }
}

TEST(Paver, EmptySetGivesACompleteEmptyPavingWithoutComponents) {
  Tape t(2);
  const Term f = sqr(t.var(0)) + sqr(t.var(1));
  const Hc4<2> none(t, {{f, Interval(-2.0, -1.0)}});
  for (Mode mode : {Mode::kBisect, Mode::kContract}) {
    const Paving<2> p = pave(none, none, Box<2>::filled(Interval(-1.0, 1.0)), options(mode, 0.01));
    EXPECT_TRUE(p.complete());
    EXPECT_EQ(p.size(), 0u);
    EXPECT_EQ(p.stats.boxes_evaluated, 1u);
    std::vector<Component<2>> comps(3);
    EXPECT_EQ(connected_components(p, &comps), 0);
    EXPECT_TRUE(comps.empty());
  }
}

TEST(Paver, BoxLimitStopsTheRunIncompleteAndStillCoversTheSet) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const auto pts = sample_inside(shell, kCube, 3000, rng);
  for (int threads : {1, 2}) {
    PaverOptions o = options(Mode::kContract, 0.02, threads);
    o.max_boxes = 5000;
    const Paving<3> p = pave(shell, shell, kCube, o);
    EXPECT_EQ(p.stats.termination, Termination::kBoxLimit);
    EXPECT_TRUE(p.stats.incomplete());
    EXPECT_LE(p.size(), o.max_boxes);
    EXPECT_GT(p.stats.unprocessed, 0u);
    EXPECT_EQ(uncovered(p, pts), 0);
  }
}

TEST(Paver, DeadlineStopsTheRunIncompleteAndStillCoversTheSet) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const auto pts = sample_inside(shell, kCube, 3000, rng);
  for (int threads : {1, 2}) {
    PaverOptions o = options(Mode::kBisect, 1e-3, threads);
    o.deadline = PaverOptions::Clock::now() + std::chrono::milliseconds(30);
    const Paving<3> p = pave(shell, kCube, o);
    EXPECT_EQ(p.stats.termination, Termination::kDeadline);
    EXPECT_EQ(uncovered(p, pts), 0);
  }
}

TEST(Paver, EvaluationLimitStopsTheRunIncompleteAndStillCoversTheSet) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const auto pts = sample_inside(shell, kCube, 3000, rng);
  PaverOptions o = options(Mode::kContract, 0.01);
  o.max_evaluations = 20000;
  const Paving<3> p = pave(shell, shell, kCube, o);
  EXPECT_EQ(p.stats.termination, Termination::kEvaluationLimit);
  EXPECT_EQ(p.stats.boxes_evaluated, 20000u);
  EXPECT_EQ(uncovered(p, pts), 0);
}

TEST(Paver, KeptOutsideBoxesCompleteAPartitionOfTheInitialBox) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<2> rings = testing::crossing_rings();
  const Box<2> x0 = Box<2>::filled(Interval(-4.0, 4.0));
  for (Mode mode : {Mode::kBisect, Mode::kContract}) {
    PaverOptions o = options(mode, 0.05);
    o.keep_outside = true;
    const Paving<2> p = pave(rings, rings, x0, o);
    EXPECT_NEAR(volume(p.inner) + volume(p.boundary) + volume(p.outside), x0.volume(), 1e-9);
    const PointIndex<2> out(x0, p.outside);
    for (int s = 0; s < 20000; ++s) {
      const Point<2> q = testing::uniform_point(x0, rng);
      const long i = out.find(q);
      if (i >= 0) {
        EXPECT_NE(testing::classify<2>(rings, q), Verdict::kInside);
      }
    }
    const Paving<2> lean = pave(rings, rings, x0, options(mode, 0.05));
    EXPECT_EQ(lean.inner.size(), p.inner.size());
    EXPECT_EQ(lean.boundary.size(), p.boundary.size());
  }
}

TEST(Paver, OutsideBoxesAndUnevenCutsAreTheSameForAnyThreadCount) {
  const Hc4<2> rings = testing::crossing_rings();
  const Box<2> x0 = Box<2>::filled(Interval(-4.0, 4.0));
  for (Mode mode : {Mode::kBisect, Mode::kContract}) {
    PaverOptions o = options(mode, 0.01, 1);
    o.keep_outside = true;
    o.bisection_ratio = 0.45;
    const Paving<2> one = pave(rings, rings, x0, o);
    o.threads = 2;
    const Paving<2> two = pave(rings, rings, x0, o);
    ASSERT_GT(one.outside.size(), 200u);
    expect_same_paving(one, two);
  }
}

TEST(Paver, UnevenBisectionRatioStillCoversTheSet) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  PaverOptions o = options(Mode::kContract, 0.1);
  o.bisection_ratio = 0.45;
  const Paving<3> p = pave(shell, shell, kCube, o);
  ASSERT_TRUE(p.complete());
  EXPECT_EQ(uncovered(p, sample_inside(shell, kCube, 3000, rng)), 0);
  std::vector<Component<3>> comps;
  EXPECT_EQ(connected_components(p, &comps), 1);
}

// A separator made of a test and a contractor paves exactly as the contract mode does with them,
// also keeping outside boxes, with uneven cuts and on several threads.
TEST(Paver, SeparatorOfATestAndAContractorPavesAsTheContractMode) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> contract = pave(shell, shell, kCube, options(Mode::kContract, 0.1));
  const Paving<3> separated =
      pave_separated(separator<3>(shell, shell), kCube, options(Mode::kBisect, 0.1));
  ASSERT_GT(separated.inner.size(), 100u);
  expect_same_paving(contract, separated);
  const Hc4<2> rings = testing::crossing_rings();
  const Box<2> x0 = Box<2>::filled(Interval(-4.0, 4.0));
  PaverOptions o = options(Mode::kContract, 0.01, 1);
  o.keep_outside = true;
  o.bisection_ratio = 0.45;
  const Paving<2> a = pave(rings, rings, x0, o);
  o.threads = 2;
  const Paving<2> b = pave_separated(separator<2>(rings, rings), x0, o);
  ASSERT_GT(b.outside.size(), 200u);
  expect_same_paving(a, b);
}

#if defined(__SSE2__)
// A separator that notes whether any thread it ran on flushed subnormals (FTZ or DAZ).
struct FlushWatch {
  const Hc4<3>* shell;
  std::atomic<int>* flushed;
  std::atomic<int>* calls;
  Verdict separate(Box<3>& x) const {
    calls->fetch_add(1, std::memory_order_relaxed);
    if (subnormals_flushed()) flushed->fetch_add(1, std::memory_order_relaxed);
    shell->contract(x);
    return x.is_empty() ? Verdict::kOutside : shell->test(x);
  }
};

// Whatever FTZ/DAZ the calling thread and TBB's workers were left with (a -ffast-math library in
// the process sets them), every box is separated without them, the same paving results, and the
// caller's settings are back afterwards (A3 in docs/guarantee.md).
TEST(Paver, PavesWithoutFlushToZeroWhateverTheThreadsHadSet) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> clean = pave(shell, shell, kCube, options(Mode::kContract, 0.02, 1));
  constexpr unsigned kFlush = (1u << 15) | (1u << 6);
  const unsigned before = _mm_getcsr();
  // TBB's workers keep the settings their tasks leave: set them on every worker that runs one.
  tbb::task_arena arena(2);
  arena.execute([&] { tbb::parallel_for(0, 64, [&](int) { _mm_setcsr(_mm_getcsr() | kFlush); }); });
  _mm_setcsr(before | kFlush);
  ASSERT_TRUE(subnormals_flushed());
  std::atomic<int> flushed{0}, calls{0};
  const FlushWatch watch{&shell, &flushed, &calls};
  for (int threads : {1, 2}) {
    const Paving<3> p = pave_separated(watch, kCube, options(Mode::kBisect, 0.02, threads));
    expect_same_paving(clean, p);
  }
  const bool still_flushing = subnormals_flushed();
  _mm_setcsr(before);
  EXPECT_GT(calls.load(), 1000);
  EXPECT_EQ(flushed.load(), 0) << "boxes separated with FTZ or DAZ on";
  EXPECT_TRUE(still_flushing) << "the caller's settings were not put back";
}
#endif

TEST(Paver, SeparatorLimitsGiveIncompletePavingsThatStillCoverTheSet) {
  std::mt19937_64 rng(testing::seed_from_test_name());
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const auto sep = separator<3>(shell, shell);
  PaverOptions o = options(Mode::kContract, 0.02, 2);
  o.max_boxes = 3000;
  const Paving<3> p = pave_separated(sep, kCube, o);
  EXPECT_EQ(p.stats.termination, Termination::kBoxLimit);
  EXPECT_LE(p.size(), 3000u);
  EXPECT_EQ(uncovered(p, sample_inside(shell, kCube, 3000, rng)), 0);
  o = options(Mode::kContract, 0.0);
  EXPECT_THROW(pave_separated(sep, kCube, o), InvalidInput);
}

// Pavings run at once from several threads share the arena of their thread count: each is still
// the paving one thread makes.
TEST(Paver, ConcurrentPavingsFromSeveralThreadsAreEachTheSingleThreadedOne) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const Paving<3> reference = pave(shell, shell, kCube, options(Mode::kContract, 0.1, 1));
  std::vector<Paving<3>> results(8);
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t) {
    callers.emplace_back([&, t] {
      for (int r = 0; r < 2; ++r)
        results[2 * t + r] = pave(shell, shell, kCube, options(Mode::kContract, 0.1, 2 + r));
    });
  }
  for (std::thread& c : callers) c.join();
  for (const Paving<3>& p : results) expect_same_paving(reference, p);
}

TEST(Paver, BadOptionsAndInitialBoxesAreRejected) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  PaverOptions o;
  o.epsilon = 0.0;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  o = PaverOptions();
  o.max_boxes = 0;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  o = PaverOptions();
  o.bisection_ratio = 1.5;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  o = PaverOptions();
  o.threads = kMaxThreads + 1;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  o.threads = -1;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  o = PaverOptions();
  o.contract_wider_than = -1.0;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  o.contract_wider_than = NAN;
  EXPECT_THROW(pave(shell, kCube, o), InvalidInput);
  EXPECT_THROW(pave(shell, Box<3>::empty(), PaverOptions()), InvalidInput);
  EXPECT_THROW(pave(shell, Box<3>::filled(Interval(0.0, INFINITY)), PaverOptions()), InvalidInput);
}

TEST(Paver, OutwardRoundingHoldsInEveryWorkerThread) {
  std::atomic<int> failures{0};
  tbb::parallel_for(0, 64, [&](int) {
    if (!interval_self_check()) ++failures;
  });
  EXPECT_EQ(failures.load(), 0);
}

}  // namespace
}  // namespace setloc::sivia
