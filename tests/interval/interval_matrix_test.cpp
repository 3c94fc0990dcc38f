// Eigen matrices of intervals (setloc/interval_matrix.hpp): every coefficient of a product, a
// dot or a cross product encloses the exact value for every choice of points in the operands.
// The points have 20 fraction bits, so that products and sums of three are exact in __float128
// and containment is checked against the exact value.
#include "setloc/interval_matrix.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace setloc {
namespace {

using Q = __float128;

double coarse(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> k(-(8 << 20), 8 << 20);
  return std::ldexp(static_cast<double>(k(rng)), -20);
}

// An interval of coarse bounds, and a coarse point inside it.
struct Sampled {
  Interval x;
  double p;
};
Sampled sampled(std::mt19937_64& rng, int kind) {
  double a = coarse(rng), b = coarse(rng);
  if (a > b) std::swap(a, b);
  if (kind == 0) b = a;  // a point interval
  std::uniform_int_distribution<int> pick(0, 2);
  const int where = pick(rng);
  const double p = where == 0   ? a
                   : where == 1 ? b
                                : std::ldexp(std::round(std::ldexp(0.5 * (a + b), 20)), -20);
  return {Interval(a, b), std::fmin(std::fmax(p, a), b)};
}

bool holds(const Interval& x, Q v) { return Q(x.lo()) <= v && v <= Q(x.hi()); }

TEST(IntervalMatrix, ProductsEncloseEveryPointProduct) {
  std::mt19937_64 rng(71);
  int misses = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    IMatrix3 A;
    IVector3 x;
    Eigen::Matrix3d Ap;
    Eigen::Vector3d xp;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const Sampled s = sampled(rng, trial % 3);
        A(i, j) = s.x, Ap(i, j) = s.p;
      }
      const Sampled s = sampled(rng, trial % 3);
      x[i] = s.x, xp[i] = s.p;
    }
    const IVector3 y = A * x;
    const IMatrix3 AA = A * A.transpose();
    const Interval d = x.dot(x);
    const IVector3 c = x.cross(A.col(0));
    for (int i = 0; i < 3; ++i) {
      Q yi = 0, di = 0;
      for (int k = 0; k < 3; ++k) yi += Q(Ap(i, k)) * Q(xp[k]);
      if (!holds(y[i], yi)) ++misses;
      for (int j = 0; j < 3; ++j) {
        Q aa = 0;
        for (int k = 0; k < 3; ++k) aa += Q(Ap(i, k)) * Q(Ap(j, k));
        if (!holds(AA(i, j), aa)) ++misses;
      }
      di = Q(xp[0]) * Q(xp[0]) + Q(xp[1]) * Q(xp[1]) + Q(xp[2]) * Q(xp[2]);
      if (i == 0 && !holds(d, di)) ++misses;
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const Q ci = Q(xp[j]) * Q(Ap(k, 0)) - Q(xp[k]) * Q(Ap(j, 0));
      if (!holds(c[i], ci)) ++misses;
    }
  }
  EXPECT_EQ(misses, 0);
}

TEST(IntervalMatrix, PointOperandsGiveTheExactResultOrItsNeighbours) {
  std::mt19937_64 rng(72);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5000; ++trial) {
    const Eigen::Matrix3d Ap = Eigen::Matrix3d::NullaryExpr([&] { return u(rng); });
    const Eigen::Vector3d xp(u(rng), u(rng), u(rng));
    const IVector3 y = ivector(Eigen::Vector3d(0, 0, 0)) + Ap.cast<Interval>() * ivector(xp);
    const Eigen::Vector3d yp = Ap * xp;
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(y[i].contains(yp[i]) || std::fabs(y[i].mid() - yp[i]) < 1e-15);
      // three products and two sums, each rounded outward by one ulp at most
      EXPECT_LE(y[i].width(), 16 * std::numeric_limits<double>::epsilon() * 3.0);
    }
  }
}

// scale() and point_times() against Interval(y) * v and Eigen's product of Y.cast<Interval>(),
// bit for bit: every sign of y and of the bounds, zeros of both signs, infinite bounds, empty
// and NaN, and seeded matrices.
TEST(IntervalMatrix, PointTimesIsEigensProductBitForBit) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> ys = {0.0,     -0.0,  1.0,    -1.0, 0.1,  -3.7e10, 5e-320,
                                  -5e-320, 1e308, -1e308, inf,  -inf, nan};
  const std::vector<Interval> vs = {
      Interval(0.0),          Interval(-0.0, 0.0),       Interval(0.0, 2.5),   Interval(-2.5, 0.0),
      Interval(-1.0, 3.0),    Interval(1.0, 3.0),        Interval(-3.0, -1.0), Interval(0.7),
      Interval(-inf, 1.0),    Interval(-1.0, inf),       Interval(0.0, inf),   Interval::entire(),
      Interval(1e308, 1e308), Interval(-4e-320, 3e-320), Interval::empty()};
  const auto same = [](const Interval& a, const Interval& b) {
    if (a.is_empty() || b.is_empty()) return a.is_empty() && b.is_empty();
    return std::bit_cast<std::uint64_t>(a.lo()) == std::bit_cast<std::uint64_t>(b.lo()) &&
           std::bit_cast<std::uint64_t>(a.hi()) == std::bit_cast<std::uint64_t>(b.hi());
  };
  for (const double y : ys)
    for (const Interval& v : vs)
      EXPECT_TRUE(same(scale(y, v), Interval(y) * v)) << y << " times " << v;

  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 9);
  auto value = [&]() {
    const int k = kind(rng);
    if (k == 0) return 0.0;
    if (k == 1) return -0.0;
    return std::ldexp(u(rng), kind(rng) * 30 - 150);
  };
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Eigen::Matrix3d Y;
    IMatrix3 M;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        Y(i, j) = value();
        double a = value(), b = value();
        if (a > b) std::swap(a, b);
        M(i, j) = kind(rng) == 0 ? Interval(a) : Interval(a, b);
      }
    const IMatrix3 fast = point_times(Y, M);
    const IMatrix3 eigen = Y.cast<Interval>() * M;
    const IVector3 fast_v = point_times(Y, IVector3(M.col(0)));
    const IVector3 eigen_v = Y.cast<Interval>() * IVector3(M.col(0));
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(same(fast_v[i], eigen_v[i])) << trial;
      for (int j = 0; j < 3; ++j) EXPECT_TRUE(same(fast(i, j), eigen(i, j))) << trial;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 20000);
}

TEST(IntervalMatrix, IdentityZeroAndDecimalsByName) {
  const IMatrix3 I = IMatrix3::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(I(i, j), Interval(i == j ? 1.0 : 0.0));
  EXPECT_EQ(IVector3::Zero()[1], Interval(0.0));
  // 0.1 is not a double: its decimal enclosure is the two doubles around it
  const IVector3 d = decimal_vector(Eigen::Vector3d(0.1, -0.1, 2.0));
  EXPECT_LT(d[0].lo(), 0.1);
  EXPECT_GT(d[0].hi(), 0.1);
  EXPECT_TRUE(d[1].contains(-0.1));
  EXPECT_TRUE(d[2].contains(2.0));
  // a unit vector keeps its components within [-1, 1], even from a box touching 0
  const IVector3 n = normalized(IVector3(Interval(0.0, 1.0), Interval(1.0), Interval(0.0)));
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(n[i].subset_of(Interval(-1.0, 1.0)));
  EXPECT_TRUE(n[1].contains(1.0));
  EXPECT_TRUE(contains(n, Eigen::Vector3d(0.0, 1.0, 0.0)));
  // an unbounded operand gives unbounded, not wrong, results
  const IVector3 inf(Interval(0.0, detail::kInf), Interval(1.0), Interval(-1.0));
  EXPECT_TRUE((IMatrix3::Identity() * inf)[0].contains(1e300));
}

}  // namespace
}  // namespace setloc
