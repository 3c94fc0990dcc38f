#include "setloc/locate/distance_constraint.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace setloc {
namespace {

double g(double ri, double rj, double d2) { return (ri * ri + rj * rj - d2) / (ri * rj); }

struct RandomCase {
  Interval ri, rj;
  DistanceConstraint c;
};

RandomCase random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double d = 5.0 + 60.0 * u(rng);
  // a true sensor-like point, then a box of random size around a random place
  const double ri0 = 1.0 + 150.0 * u(rng), rj0 = 1.0 + 150.0 * u(rng);
  const double wi = std::ldexp(u(rng), -static_cast<int>(rng() % 10)) * 100.0;
  const double wj = std::ldexp(u(rng), -static_cast<int>(rng() % 10)) * 100.0;
  const double a0 = std::clamp(g(ri0, rj0, d * d), -2.0, 2.0);
  const double wa = std::ldexp(u(rng), -static_cast<int>(rng() % 14));
  RandomCase c;
  c.ri = Interval(std::fmax(0.5, ri0 - wi * u(rng)), ri0 + wi * u(rng));
  c.rj = Interval(std::fmax(0.5, rj0 - wj * u(rng)), rj0 + wj * u(rng));
  c.c.a = intersect(Interval(a0 - wa * u(rng), a0 + wa * u(rng)), Interval(-2.0, 2.0));
  c.c.d2 = sqr(Interval(d));
  return c;
}

TEST(DistanceConstraint, GRangeHoldsEverySampledValueAndIsTight) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int failures = 0;
  double worst_gap = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const RandomCase c = random_case(rng);
    const Interval range = g_range(c.ri, c.rj, c.c.d2);
    double smin = INFINITY, smax = -INFINITY;
    for (int s = 0; s < 200; ++s) {
      const double ri = s < 4 ? (s & 1 ? c.ri.hi() : c.ri.lo()) : c.ri.lo() + u(rng) * c.ri.width();
      const double rj = s < 4 ? (s & 2 ? c.rj.hi() : c.rj.lo()) : c.rj.lo() + u(rng) * c.rj.width();
      const double v = g(ri, rj, c.c.d2.mid());
      smin = std::fmin(smin, v);
      smax = std::fmax(smax, v);
      // a double evaluation of g is within a few ulps; allow 1e-12 relative
      if (v < range.lo() - 1e-12 * std::fabs(v) || v > range.hi() + 1e-12 * std::fabs(v))
        ++failures;
    }
    worst_gap = std::fmax(worst_gap, (smin - range.lo()) / (range.width() + 1e-300));
  }
  EXPECT_EQ(failures, 0);
  // The range comes from the true extrema, not an overestimating extension:
  // samples (corners included) reach close to the lower end.
  EXPECT_LT(worst_gap, 0.5);
}

using Projection = Interval (*)(const Interval&, const Interval&, const DistanceConstraint&);

class ProjectionOf : public ::testing::TestWithParam<Projection> {};

INSTANTIATE_TEST_SUITE_P(CoreAndFast, ProjectionOf,
                         ::testing::Values(&project_distance, &project_distance_fast),
                         [](const auto& info) { return info.index == 0 ? "Core" : "Fast"; });

TEST_P(ProjectionOf, NeverLosesASampledSolution) {
  const Projection project = GetParam();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int failures = 0, solutions = 0, contracted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const RandomCase c = random_case(rng);
    const Interval pi_ = project(c.ri, c.rj, c.c);
    const Interval pj = project(c.rj, c.ri, c.c);
    EXPECT_TRUE(pi_.subset_of(c.ri));
    EXPECT_TRUE(pj.subset_of(c.rj));
    if (pi_.width() < 0.9 * c.ri.width() || pi_.is_empty()) ++contracted;
    for (int s = 0; s < 300; ++s) {
      // sample along the solution curve: pick rj, a, solve for ri
      const double rj = c.rj.lo() + u(rng) * c.rj.width();
      const double a = c.c.a.lo() + u(rng) * c.c.a.width();
      const double d2 = c.c.d2.mid();
      const double disc = a * a * rj * rj - 4.0 * (rj * rj - d2);
      if (disc < 0.0) continue;
      for (double sign : {1.0, -1.0}) {
        const double ri = 0.5 * (a * rj + sign * std::sqrt(disc));
        if (!(ri > c.ri.lo() && ri < c.ri.hi())) continue;
        ++solutions;
        const double tol = 1e-9 * ri;
        if (ri < pi_.lo() - tol || ri > pi_.hi() + tol) ++failures;
        if (rj < pj.lo() - 1e-9 * rj || rj > pj.hi() + 1e-9 * rj) ++failures;
      }
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(solutions, 100000);
  EXPECT_GT(contracted, 1000);  // the contractor does contract
}

// The fast projection evaluates the same candidates as the core's, each bound rounded outward in
// two-operation steps instead of the core's: the results agree within a few ulps, and neither
// is empty where the other holds more than a point. Also with d^2 an interval, and on boxes
// outside the fast domain (then it is the core's).
TEST(DistanceConstraint, FastProjectionAgreesWithTheCoreWithinUlps) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int differ = 0, cases = 0, contracted = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 200000; ++trial) {
    RandomCase c = random_case(rng);
    if (trial % 3 == 1)
      c.c.d2 = Interval(c.c.d2.lo() * (1.0 - 1e-3 * u(rng)), c.c.d2.hi() * (1.0 + 1e-3 * u(rng)));
    if (trial % 1000 == 7) c.ri = Interval(0x1p-210, c.ri.hi());  // outside the fast domain
    for (const bool swap : {false, true}) {
      const Interval& x = swap ? c.rj : c.ri;
      const Interval& y = swap ? c.ri : c.rj;
      const Interval core = project_distance(x, y, c.c);
      const Interval fast = project_distance_fast(x, y, c.c);
      ++cases;
      if (!fast.is_empty() && fast.width() < 0.9 * x.width()) ++contracted;
      const double tol = 1e-12 * x.mag();
      if (core.is_empty() != fast.is_empty()) {
        const Interval& other = core.is_empty() ? fast : core;
        if (other.width() > tol) ++differ;
        continue;
      }
      if (core.is_empty()) continue;
      const double gap =
          std::fmax(std::fabs(core.lo() - fast.lo()), std::fabs(core.hi() - fast.hi()));
      worst = std::fmax(worst, gap / x.mag());
      if (gap > tol) ++differ;
    }
  }
  EXPECT_EQ(differ, 0) << "of " << cases;
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(contracted, 20000);
}

// DistanceSet skips a fast projection whose inputs are unchanged since it last ran: that relies on
// p(p(x, y), y) == p(x, y) bit for bit in the fast domain (also with d^2 an interval).
TEST(DistanceConstraint, FastProjectionIsIdempotentForAFixedOtherDistance) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int contracted = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    RandomCase c = random_case(rng);
    if (trial % 2 == 1)
      c.c.d2 = Interval(c.c.d2.lo() * (1.0 - 1e-3 * u(rng)), c.c.d2.hi() * (1.0 + 1e-3 * u(rng)));
    const DistanceProjection p(c.c);
    ASSERT_TRUE(p.fast_on(DistanceBox(std::array<Interval, 3>{c.ri, c.rj, c.rj})));
    for (const bool swap : {false, true}) {
      const Interval& x = swap ? c.rj : c.ri;
      const Interval& y = swap ? c.ri : c.rj;
      const Interval once = p(x, y);
      ASSERT_EQ(once, project_distance_fast(x, y, c.c));
      if (once.is_empty()) continue;
      if (!(once == x)) ++contracted;
      const Interval twice = p(once, y);
      ASSERT_EQ(twice.lo(), once.lo()) << "trial " << trial;
      ASSERT_EQ(twice.hi(), once.hi()) << "trial " << trial;
    }
  }
  EXPECT_GT(contracted, 20000);
}

TEST(DistanceConstraint, ProjectionOfABoxWithoutSolutionsIsEmpty) {
  // d = 10: r_i = r_j = 100 needs a = 2 - 0.01; [a] far from it.
  const DistanceConstraint c{Interval(0.0, 0.5), sqr(Interval(10.0))};
  EXPECT_TRUE(project_distance(Interval(99.0, 101.0), Interval(99.0, 101.0), c).is_empty());
}

// The edge r_i = 50 meets the set only near t* = 40, the minimum of g along it (g(t*) = 1.6, [a]
// 2e-4 wide around it), and each of its sample points (r_j = 39, 43 and the midpoint 41) lies
// above [a]: the edge must be kept by the range along it, not dropped for its samples. The edge
// r_i = 60 misses the set (g > 1.76 on it): the upper bound must come down to the curve.
TEST_P(ProjectionOf, KeepsAnEdgeThatMeetsTheSetOnlyBetweenItsSamplePoints) {
  const DistanceConstraint c{Interval(1.6 - 1e-4, 1.6 + 1e-4), sqr(Interval(30.0))};
  const Interval ri(50.0, 60.0), rj(39.0, 43.0);
  for (const double t : {39.0, 41.0, 43.0}) EXPECT_GT(g(50.0, t, 900.0), c.a.hi());
  EXPECT_LE(g(50.0, 40.0, 900.0), c.a.hi());
  const Interval p = GetParam()(ri, rj, c);
  EXPECT_EQ(p.lo(), 50.0);
  EXPECT_LT(p.hi(), 60.0);
  // Every sampled solution of the box lies in p, and p reaches close to the largest.
  double top = 0.0;
  for (int s = 0; s <= 4000; ++s) {
    const double y = 39.0 + s * 1e-3;
    for (const double a : {c.a.lo(), c.a.hi()}) {
      const double disc = a * a * y * y - 4.0 * (y * y - 900.0);
      if (disc < 0.0) continue;
      for (const double sign : {1.0, -1.0}) {
        const double x = 0.5 * (a * y + sign * std::sqrt(disc));
        if (x < 50.0 || x > 60.0) continue;
        EXPECT_TRUE(p.contains(x) || std::fabs(x - p.hi()) < 1e-9 * x) << x;
        top = std::fmax(top, x);
      }
    }
  }
  EXPECT_GT(top, 50.0);
  EXPECT_NEAR(p.hi(), top, 1e-3);
}

// Point a (no angle error): the feasible set is a curve, every sample point of an edge misses
// [a], and the fast projection's margins around [a] cross (a_lo_in > a_hi_in). The projection
// must still come close to the extreme r_i of the curve inside the box (within 1e-6 relative).
TEST_P(ProjectionOf, IsTightOnAThinSolutionCurve) {
  const double d = 30.0;
  const DistanceConstraint c{Interval(1.2), sqr(Interval(d))};
  const Interval ri(10.0, 200.0), rj(20.0, 21.0);
  const Interval p = GetParam()(ri, rj, c);
  double lo = INFINITY, hi = -INFINITY;
  for (int s = 0; s <= 100000; ++s) {
    const double y = 20.0 + s * 1e-5;
    const double disc = 1.44 * y * y - 4.0 * (y * y - d * d);
    if (disc < 0) continue;
    for (double sign : {1.0, -1.0}) {
      const double x = 0.5 * (1.2 * y + sign * std::sqrt(disc));
      if (x < 10.0 || x > 200.0) continue;
      lo = std::fmin(lo, x);
      hi = std::fmax(hi, x);
    }
  }
  EXPECT_NEAR(p.lo(), lo, 1e-6 * lo);
  EXPECT_NEAR(p.hi(), hi, 1e-6 * hi);
}

}  // namespace
}  // namespace setloc
