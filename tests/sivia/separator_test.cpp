// Composition of separators (sivia/separator.hpp): intersection and union of sets each decided by
// its own separator, a test as a separator, and the union of boxes. Checked against the sets'
// own tests on sampled points and boxes, and as pavings against the same sets stated as tests.
#include "sivia/separator.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "sivia/hc4.hpp"
#include "sivia/paver.hpp"
#include "sivia_testing.hpp"

namespace setloc::sivia {
namespace {

const Box<3> kCube = Box<3>::filled(Interval(-3.0, 3.0));

PaverOptions options(double epsilon) {
  PaverOptions o;
  o.mode = Mode::kContract;
  o.epsilon = epsilon;
  o.threads = 1;
  return o;
}

Box<3> random_box(std::mt19937_64& rng, double max_half) {
  std::uniform_real_distribution<double> c(-3.0, 3.0), w(0.0, max_half);
  Box<3> b;
  for (int k = 0; k < 3; ++k) {
    const double m = c(rng);
    b[k] = Interval(m - w(rng), m + w(rng));
  }
  return b;
}

// What a composed separator says of a box must hold at every sampled point of what it leaves,
// and no sampled point of the set may be cut off. `member` decides a point exactly enough
// (kUnknown for points on a boundary).
template <class Sep, class Member>
void check_on_random_boxes(const Sep& sep, const Member& member, std::uint64_t seed, int* inside,
                           int* outside) {
  std::mt19937_64 rng(seed);
  for (int n = 0; n < 20000; ++n) {
    const Box<3> b = random_box(rng, n % 2 ? 0.05 : 1.0);
    Box<3> x = b;
    const Verdict v = sep.separate(x);
    ASSERT_TRUE(x.subset_of(b));
    if (v == Verdict::kInside) ++*inside;
    if (v == Verdict::kOutside) ++*outside;
    for (int s = 0; s < 20; ++s) {
      const Point<3> p = testing::uniform_point(b, rng);
      const Verdict m = member(p);
      if (m == Verdict::kInside) {
        ASSERT_NE(v, Verdict::kOutside) << n;
        ASSERT_TRUE(x.contains(p)) << n;
      }
      if (v == Verdict::kInside && x.contains(p)) {
        ASSERT_NE(m, Verdict::kOutside) << n;
      }
    }
  }
}

TEST(SeparatorIntersection, KeepsEveryPointOfBothSetsAndProvesOnlyTheirCommonPart) {
  // A shell 1 <= |x| <= 2 and a ball of radius 1.2 around (1, 0, 0), as HC4 and as BallUnion.
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const testing::BallUnion<3> ball({Point<3>{1.0, 0.0, 0.0}}, 1.2);
  const auto both = intersection<3>(separator<3>(shell, shell), separator<3>(ball, ball));
  const auto member = [&](const Point<3>& p) {
    const Verdict a = testing::classify<3>(shell, p), b = testing::classify<3>(ball, p);
    if (a == Verdict::kOutside || b == Verdict::kOutside) return Verdict::kOutside;
    return a == Verdict::kInside && b == Verdict::kInside ? Verdict::kInside : Verdict::kUnknown;
  };
  int inside = 0, outside = 0;
  check_on_random_boxes(both, member, 51, &inside, &outside);
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 2000);
}

TEST(SeparatorUnion, KeepsEveryPointOfEitherSetAndProvesOnlyWhatOneHolds) {
  const testing::BallUnion<3> left({Point<3>{-1.0, 0.0, 0.0}}, 1.0);
  const testing::BallUnion<3> right({Point<3>{1.2, 0.5, 0.0}}, 0.8);
  const auto either = union_of_sets<3>(separator<3>(left, left), separator<3>(right, right));
  const auto member = [&](const Point<3>& p) {
    const Verdict a = testing::classify<3>(left, p), b = testing::classify<3>(right, p);
    if (a == Verdict::kInside || b == Verdict::kInside) return Verdict::kInside;
    return a == Verdict::kOutside && b == Verdict::kOutside ? Verdict::kOutside : Verdict::kUnknown;
  };
  int inside = 0, outside = 0;
  check_on_random_boxes(either, member, 52, &inside, &outside);
  EXPECT_GT(inside, 200);
  EXPECT_GT(outside, 2000);
}

TEST(BoxUnion, SeparatesToTheHullOfTheIntersectionsAndTestsWithoutContracting) {
  const std::vector<Box<3>> boxes = {Box<3>::filled(Interval(0.0, 1.0)),
                                     Box<3>::filled(Interval(2.0, 2.5))};
  const BoxUnion<3> u(&boxes);
  Box<3> x = Box<3>::filled(Interval(0.5, 2.2));
  EXPECT_EQ(u.test(x), Verdict::kUnknown);
  EXPECT_EQ(u.separate(x), Verdict::kUnknown);
  EXPECT_EQ(x, Box<3>::filled(Interval(0.5, 2.2)));  // the hull of [0.5, 1]³ and [2, 2.2]³
  Box<3> in = Box<3>::filled(Interval(0.2, 0.4));
  EXPECT_EQ(u.separate(in), Verdict::kInside);
  Box<3> gap = Box<3>::filled(Interval(1.2, 1.8));
  EXPECT_EQ(u.test(gap), Verdict::kOutside);
  EXPECT_EQ(u.separate(gap), Verdict::kOutside);
  // A box meeting one box only is cut to the intersection, which is inside.
  Box<3> corner = Box<3>::filled(Interval(0.8, 1.5));
  EXPECT_EQ(u.separate(corner), Verdict::kInside);
  EXPECT_EQ(corner, Box<3>::filled(Interval(0.8, 1.0)));
  // Touching faces count (closed boxes).
  Box<3> touch = Box<3>::filled(Interval(1.0, 1.5));
  EXPECT_NE(u.separate(touch), Verdict::kOutside);
  const std::vector<Box<3>> none;
  Box<3> any = kCube;
  EXPECT_EQ(BoxUnion<3>(&none).separate(any), Verdict::kOutside);
}

// The tree over the boxes answers as a scan of every box would: thousands of random boxes (some
// empty, some points, some nested), random queries of every size.
TEST(BoxUnion, AnswersAsAScanOfEveryBox) {
  std::mt19937_64 rng(54);
  for (const int count : {0, 1, 7, 9, 100, 5000}) {
    std::vector<Box<3>> boxes;
    for (int k = 0; k < count; ++k) {
      Box<3> b = random_box(rng, k % 5 == 0 ? 0.0 : 0.3);
      if (k % 97 == 3) b = Box<3>::empty();
      boxes.push_back(b);
    }
    const BoxUnion<3> u(&boxes);
    for (int n = 0; n < 3000; ++n) {
      const Box<3> x = random_box(rng, n % 3 == 0 ? 0.02 : 0.6);
      Box<3> h = Box<3>::empty();
      bool meets = false, holds_x = false;
      for (const Box<3>& b : boxes) {
        if (b.is_empty() || !b.intersects(x)) continue;
        meets = true;
        holds_x = holds_x || x.subset_of(b);
        h = hull(h, intersect(x, b));
      }
      bool holds_h = false;
      for (const Box<3>& b : boxes)
        holds_h = holds_h || (!b.is_empty() && !h.is_empty() && h.subset_of(b));
      const Verdict want_test = holds_x ? Verdict::kInside
                                : meets ? Verdict::kUnknown
                                        : Verdict::kOutside;
      ASSERT_EQ(u.test(x), want_test) << count << " " << n;
      Box<3> y = x;
      const Verdict v = u.separate(y);
      ASSERT_EQ(y, h) << count << " " << n;
      ASSERT_EQ(v, h.is_empty() ? Verdict::kOutside
                   : holds_h    ? Verdict::kInside
                                : Verdict::kUnknown);
    }
  }
}

// The paving of "the boxes AND the shell", composed as separators, holds every sampled point of
// the intersection and nothing the test form proves outside; test_only() contracts nothing and
// gives the plain SIVIA's paving.
TEST(SeparatorIntersection, PavesTheSameSetAsTheIntersectionOfTests) {
  const Hc4<3> shell = testing::shell(1.0, 2.0);
  const std::vector<Box<3>> boxes = {Box<3>::filled(Interval(0.0, 1.5)),
                                     Box<3>::filled(Interval(-1.6, -0.4))};
  const BoxUnion<3> u(&boxes);
  const Paving<3> composed =
      pave_separated(intersection<3>(u, separator<3>(shell, shell)), kCube, options(0.05));
  const Paving<3> tested = pave(intersection_test<3>(u, shell), kCube, options(0.05));
  const Paving<3> plain =
      pave_separated(intersection<3>(test_only<3>(u), test_only<3>(shell)), kCube, options(0.05));
  std::mt19937_64 rng(53);
  const auto pts = testing::sample_inside(intersection_test<3>(u, shell), kCube, 2000, rng);
  ASSERT_EQ(pts.size(), 2000u);
  EXPECT_EQ(testing::uncovered(composed, pts), 0);
  EXPECT_EQ(testing::uncovered(tested, pts), 0);
  EXPECT_EQ(testing::uncovered(plain, pts), 0);
  EXPECT_EQ(plain.stats.boxes_evaluated, tested.stats.boxes_evaluated);
  EXPECT_EQ(plain.boundary.size(), tested.boundary.size());
  EXPECT_LT(composed.stats.boxes_evaluated, tested.stats.boxes_evaluated);
  EXPECT_LE(volume(composed.boundary) + volume(composed.inner),
            volume(tested.boundary) + volume(tested.inner) + 1e-12);
}

}  // namespace
}  // namespace setloc::sivia
