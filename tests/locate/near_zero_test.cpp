// Edges of the guaranteed path where a distance reaches 0 (the sensor next to
// a beacon): the projection, the exact range of g, the inclusion tests, the
// contractor, the separator, HC4 and the prediction, on boxes touching 0,
// point boxes, [0, 0] and unbounded boxes, each checked against the exact
// constraint evaluated in 113-bit arithmetic.
#include <gtest/gtest.h>
#include <quadmath.h>

#include <cmath>
#include <random>

#include "locate_testing.hpp"
#include "prediction.hpp"
#include "setloc/locate/certificate.hpp"
#include "setloc/locate/distance_constraint.hpp"
#include "setloc/locate/distance_set.hpp"
#include "sivia/paver.hpp"

namespace setloc {
namespace {

using quad = __float128;

using testing::scaled;

// g(ri, rj) = (ri^2 + rj^2 - d2) / (ri rj) in 113-bit arithmetic: within
// 1e-25 relative of the exact value for doubles ri, rj > 0 and d2.
quad g_exact(double ri, double rj, double d2) {
  const quad x = ri, y = rj;
  return (x * x + y * y - static_cast<quad>(d2)) / (x * y);
}

TEST(NearZero, TheIssuesUnitCaseProjectsFromZeroToTheTangent) {
  // a = [0.99, 1.01], d^2 = 100, r_i in [0, 20], r_j in [5, 15]: the point
  // (1, 10.462429422585638) satisfies the constraint with a = 1.
  const DistanceConstraint c{Interval(0.99, 1.01), Interval(100.0)};
  const Interval ri(0.0, 20.0), rj(5.0, 15.0);
  EXPECT_NEAR(static_cast<double>(g_exact(1.0, 10.462429422585638, 100.0)), 1.0, 1e-12);
  const Interval p = project_distance(ri, rj, c);
  EXPECT_EQ(p.lo(), 0.0) << p;
  EXPECT_GT(p.hi(), 11.58);
  EXPECT_LT(p.hi(), 11.60);
  EXPECT_TRUE(project_distance(rj, ri, c).contains(10.462429422585638));
  EXPECT_TRUE(g_range(ri, rj, c.d2).contains(1.0));
  // Just above zero the answer was already right: it must be the same.
  const Interval q = project_distance(Interval(1e-300, 20.0), rj, c);
  EXPECT_NEAR(q.hi(), p.hi(), 1e-9);
}

TEST(NearZero, APointBoxAtZeroIsFeasibleExactlyWhereTheOtherDistanceIsTheBeaconSpacing) {
  // r_i = 0 is the sensor at beacon i: then r_j = d whatever a is.
  const DistanceConstraint c{Interval(-0.5, 0.5), Interval(100.0)};
  EXPECT_EQ(project_distance(Interval(0.0), Interval(5.0, 15.0), c), Interval(0.0));
  EXPECT_TRUE(project_distance(Interval(0.0), Interval(11.0, 15.0), c).is_empty());
  EXPECT_TRUE(project_distance(Interval(0.0), Interval(0.0), c).is_empty());
  // The range of g next to the edge: unbounded on the side of the sign of r_j^2 - d^2.
  EXPECT_EQ(g_range(Interval(0.0), Interval(5.0, 15.0), c.d2), Interval::entire());
  EXPECT_EQ(g_range(Interval(0.0, 1.0), Interval(11.0, 15.0), c.d2).hi(), INFINITY);
  EXPECT_EQ(g_range(Interval(0.0, 1.0), Interval(1.0, 9.0), c.d2).lo(), -INFINITY);
  EXPECT_FALSE(g_range(Interval(0.0), Interval(0.0), c.d2).is_empty());
}

TEST(NearZero, UnboundedBoxesGiveContainingResults) {
  const DistanceConstraint c{Interval(0.5, 1.5), Interval(900.0)};
  const double inf = INFINITY;
  EXPECT_EQ(g_range(Interval(0.0, inf), Interval(10.0, inf), c.d2), Interval::entire());
  const Interval p = project_distance(Interval(0.0, inf), Interval(10.0, 20.0), c);
  EXPECT_FALSE(p.is_empty());
  EXPECT_TRUE(
      p.contains(0.5 * (10.0 + std::sqrt(100.0 - 4.0 * (100.0 - 900.0)))));  // a = 1, r_j = 10
  EXPECT_FALSE(project_distance(Interval(10.0, 20.0), Interval(0.0, inf), c).is_empty());
}

// A box of (r_i, r_j) of one of the edge kinds, around a feasible point near
// beacon i or j, and a constraint it satisfies.
struct EdgeCase {
  Interval ri, rj;
  DistanceConstraint c;
  double d2 = 0.0;
};

EdgeCase edge_case(int kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double d = 5.0 + 60.0 * u(rng);
  const double near =
      1.5 * u(rng) * (kind % 3 == 0 ? std::ldexp(1.0, -static_cast<int>(rng() % 30)) : 1.0);
  const double far = std::fabs(d - near) + 2.0 * near * u(rng);
  double ri0 = near, rj0 = far;
  if (kind == 1 || kind == 5) std::swap(ri0, rj0);  // near beacon j
  const double a0 = std::clamp(static_cast<double>(g_exact(ri0, rj0, d * d)), -2.0, 2.0);
  const double wa = std::ldexp(u(rng), -static_cast<int>(rng() % 20));
  EdgeCase e;
  e.d2 = d * d;
  e.c = {intersect(Interval(a0 - wa * u(rng), a0 + wa * u(rng)), Interval(-2.0, 2.0)),
         Interval(e.d2)};
  const double w = std::ldexp(u(rng), -static_cast<int>(rng() % 12)) * 20.0;
  const Interval around_i(std::fmax(0.0, ri0 - w * u(rng)), ri0 + w * u(rng));
  const Interval around_j(std::fmax(0.0, rj0 - w * u(rng)), rj0 + w * u(rng));
  switch (kind) {
    case 0:  // r_i.lo == 0
      e.ri = Interval(0.0, around_i.hi());
      e.rj = around_j;
      break;
    case 1:  // r_j.lo == 0
      e.ri = around_i;
      e.rj = Interval(0.0, around_j.hi());
      break;
    case 2:  // both
      e.ri = Interval(0.0, around_i.hi());
      e.rj = Interval(0.0, around_j.hi());
      break;
    case 3:  // a point r_i, r_j touching 0
      e.ri = Interval(ri0);
      e.rj = Interval(0.0, around_j.hi());
      break;
    case 4:  // [0, 0] x a box
      e.ri = Interval(0.0);
      e.rj = around_j;
      break;
    default:  // unbounded above, touching 0
      e.ri = Interval(0.0, INFINITY);
      e.rj = Interval(around_j.lo(), INFINITY);
      break;
  }
  return e;
}

TEST(NearZero, ProjectionAndRangeHoldEverySampledSolutionOnBoxesTouchingZero) {
  std::mt19937_64 rng(1313);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int failures = 0, solutions = 0, zero_edges = 0;
  for (int trial = 0; trial < scaled(60000); ++trial) {
    const int kind = trial % 6;
    const EdgeCase e = edge_case(kind, rng);
    const Interval pi_ = project_distance(e.ri, e.rj, e.c);
    const Interval pj = project_distance(e.rj, e.ri, e.c);
    const Interval range = g_range(e.ri, e.rj, e.c.d2);
    if (!pi_.subset_of(e.ri) || !pj.subset_of(e.rj) || range.is_empty()) ++failures;
    // The closure point (0, d): the sensor at beacon i.
    const double d = std::sqrt(e.d2);
    if (e.ri.lo() == 0.0 && e.rj.contains(d)) {
      ++zero_edges;
      if (!pi_.contains(0.0)) ++failures;
    }
    const double rj_hi = std::isfinite(e.rj.hi()) ? e.rj.hi() : e.rj.lo() + 200.0;
    for (int s = 0; s < 200; ++s) {
      // along the solution curve: r_j (ends included), a (ends included), then r_i
      const double rj = s < 2 ? (s ? rj_hi : e.rj.lo()) : e.rj.lo() + u(rng) * (rj_hi - e.rj.lo());
      const double a = s % 3 == 0   ? e.c.a.lo()
                       : s % 3 == 1 ? e.c.a.hi()
                                    : e.c.a.lo() + u(rng) * e.c.a.width();
      const quad disc =
          static_cast<quad>(a) * a * rj * rj - 4 * (static_cast<quad>(rj) * rj - e.d2);
      if (disc < 0) continue;
      for (const int sign : {1, -1}) {
        const double ri = static_cast<double>((static_cast<quad>(a) * rj + sign * sqrtq(disc)) / 2);
        if (!(ri >= e.ri.lo() && ri <= e.ri.hi())) continue;
        ++solutions;
        const double ti = 1e-9 * ri + 1e-12, tj = 1e-9 * rj + 1e-12;
        if (ri < pi_.lo() - ti || ri > pi_.hi() + ti) ++failures;
        if (rj < pj.lo() - tj || rj > pj.hi() + tj) ++failures;
        if (ri > 0.0 && rj > 0.0) {
          const double gv = static_cast<double>(g_exact(ri, rj, e.d2));
          if (gv < range.lo() - 1e-9 * (1 + std::fabs(gv)) ||
              gv > range.hi() + 1e-9 * (1 + std::fabs(gv)))
            ++failures;
        }
      }
    }
    // g itself at points of the box, down to tiny distances
    for (int s = 0; s < 20; ++s) {
      const double ri_hi = std::isfinite(e.ri.hi()) ? e.ri.hi() : 1e3;
      const double ri =
          e.ri.lo() + (s < 5 ? std::ldexp(1.0, -10 * s) : u(rng)) * (ri_hi - e.ri.lo());
      const double rj = e.rj.lo() + u(rng) * (rj_hi - e.rj.lo());
      if (!(ri > 0.0 && rj > 0.0)) continue;
      const quad gq = g_exact(ri, rj, e.d2);
      if (!std::isfinite(static_cast<double>(gq))) continue;
      const double gv = static_cast<double>(gq);
      if (gv < range.lo() - 1e-9 * (1 + std::fabs(gv)) ||
          gv > range.hi() + 1e-9 * (1 + std::fabs(gv)))
        ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_GT(solutions, scaled(60000) * 20);
  EXPECT_GT(zero_edges, scaled(60000) / 20);
}

// Three beacons and a sensor within 1.5 m of beacon 0, its a_p computed in
// 113-bit arithmetic from the double distances (so that the double point r
// is a solution), widened by a random amount.
struct NearScene {
  IVector3 a, d2;
  std::array<double, 3> d2_point{};
  Eigen::Vector3d r;
};

NearScene near_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (;;) {
    std::array<Eigen::Vector3d, 3> b;
    for (auto& p : b) p = Eigen::Vector3d(60 * u(rng), 60 * u(rng), 6 * u(rng));
    const Eigen::Vector3d dir =
        Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    const double rho = 1.5 * u(rng) * std::ldexp(1.0, -static_cast<int>(rng() % 20)) + 1e-9;
    const Eigen::Vector3d sensor = b[0] + rho * dir;
    NearScene s;
    bool ok = true;
    for (int k = 0; k < 3; ++k) s.r[k] = (b[k] - sensor).norm();
    for (int p = 0; p < 3; ++p) {
      const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
      s.d2_point[p] = (b[i] - b[j]).squaredNorm();
      ok = ok && s.d2_point[p] > 100.0;
      const double a = static_cast<double>(g_exact(s.r[i], s.r[j], s.d2_point[p]));
      ok = ok && a > -2.0 && a < 2.0;
      const double w = 1e-12 + std::ldexp(u(rng), -static_cast<int>(rng() % 30));
      s.a[p] =
          intersect(Interval(a - w * u(rng) - 1e-13, a + w * u(rng) + 1e-13), Interval(-2.0, 2.0));
      s.d2[p] = Interval(s.d2_point[p]);
    }
    if (ok) return s;
  }
}

DistanceBox box_around(const NearScene& s, int kind, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DistanceBox x;
  for (int k = 0; k < 3; ++k) {
    const double w = std::ldexp(u(rng), -static_cast<int>(rng() % 14)) * 10.0;
    x[k] = Interval(std::fmax(0.0, s.r[k] - w * u(rng)), s.r[k] + w * u(rng));
  }
  x[0] = Interval(0.0, x[0].hi());                                  // touching the beacon
  if (kind == 1) x[1] = Interval(s.r[1]), x[2] = Interval(s.r[2]);  // point boxes
  if (kind == 2) x[0] = Interval(s.r[0]);
  if (kind == 3) x[1] = Interval(x[1].lo(), INFINITY);
  return x;
}

bool holds(const DistanceBox& x, const Eigen::Vector3d& r) {
  return !x.is_empty() && x[0].contains(r[0]) && x[1].contains(r[1]) && x[2].contains(r[2]);
}

bool feasible(const NearScene& s, const Eigen::Vector3d& r) {
  for (int p = 0; p < 3; ++p) {
    const int i = kBeaconPairs[p][0], j = kBeaconPairs[p][1];
    if (!(r[i] > 0.0 && r[j] > 0.0)) return false;
    const quad g = g_exact(r[i], r[j], s.d2_point[p]);
    if (!(g >= s.a[p].lo() && g <= s.a[p].hi())) return false;
  }
  return true;
}

TEST(NearZero, EveryTestContractorAndSeparatorKeepsTheTruthOnBoxesTouchingTheBeacon) {
  std::mt19937_64 rng(1314);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int lost = 0, wrong_inside = 0, inside_boxes = 0;
  for (int trial = 0; trial < scaled(40000); ++trial) {
    const NearScene s = near_scene(rng);
    const DistanceSet set(s.a, s.d2);
    const NaturalDistanceTest natural(set);
    const sivia::Hc4<3> hc4 = distance_hc4(set);
    const DistanceBox x = box_around(s, trial % 4, rng);
    // The distance set's contractor, test and separator (contract mode), the
    // paper's natural test (bisect) and HC4.
    DistanceBox y = x;
    set.contract(y);
    if (!holds(y, s.r)) ++lost;
    if (set.test(x) == sivia::Verdict::kOutside) ++lost;
    if (set.test(y) == sivia::Verdict::kOutside) ++lost;
    DistanceBox z = x;
    if (set.separate(z) == sivia::Verdict::kOutside || !holds(z, s.r)) ++lost;
    if (natural.test(x) == sivia::Verdict::kOutside) ++lost;
    DistanceBox h = x;
    hc4.contract(h);
    if (!holds(h, s.r) || hc4.test(h) == sivia::Verdict::kOutside) ++lost;
    // "inside" is a proof: every point of the box is a solution.
    const bool says_inside = set.test(x) == sivia::Verdict::kInside ||
                             natural.test(x) == sivia::Verdict::kInside ||
                             hc4.test(x) == sivia::Verdict::kInside;
    if (says_inside && x.is_bounded()) {
      ++inside_boxes;
      for (int k = 0; k < 20; ++k) {
        Eigen::Vector3d p;
        for (int c = 0; c < 3; ++c) p[c] = x[c].lo() + u(rng) * x[c].width();
        if (p.minCoeff() > 0.0 && !feasible(s, p)) ++wrong_inside;
      }
    }
  }
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(wrong_inside, 0) << "of " << inside_boxes << " inside boxes";
}

TEST(NearZero, PavingsOfBoxesTouchingTheBeaconCoverTheTruthWithEveryMethod) {
  std::mt19937_64 rng(1315);
  int lost = 0;
  for (int trial = 0; trial < scaled(400); ++trial) {
    const NearScene s = near_scene(rng);
    const DistanceSet set(s.a, s.d2);
    const sivia::Hc4<3> hc4 = distance_hc4(set);
    DistanceBox x;
    for (int k = 0; k < 3; ++k) x[k] = Interval(std::fmax(0.0, s.r[k] - 2.0), s.r[k] + 2.0);
    x[0] = Interval(0.0, x[0].hi());
    sivia::PaverOptions po;
    po.epsilon = 0.05;
    po.threads = 1;
    const auto covers = [&](const sivia::Paving<3>& p) {
      for (std::size_t i = 0; i < p.size(); ++i)
        if (holds(p.box(i).box, s.r)) return true;
      return false;
    };
    po.mode = sivia::Mode::kContract;
    if (!covers(sivia::pave_separated(set, x, po))) ++lost;
    if (!covers(sivia::pave(set, set, x, po))) ++lost;
    if (!covers(sivia::pave(hc4, hc4, x, po))) ++lost;
    po.mode = sivia::Mode::kBisect;
    if (!covers(sivia::pave(NaturalDistanceTest(set), x, po))) ++lost;
  }
  EXPECT_EQ(lost, 0);
}

TEST(NearZero, KrawczykNeverClaimsNoSolutionNextToABeacon) {
  std::mt19937_64 rng(1317);
  int wrong = 0, proven = 0;
  for (int trial = 0; trial < scaled(4000); ++trial) {
    const NearScene s = near_scene(rng);
    const DistanceBox x = box_around(s, trial % 4, rng);
    DistanceBox hull = x;
    if (trial % 2)
      hull[0] = Interval(s.r[0] * 0.5, s.r[0] * 1.5);  // away from 0, holding the truth
    const Uniqueness u = krawczyk_distances(hull, s.a, s.d2);
    if (u == Uniqueness::kNoSolution) ++wrong;
    if (u == Uniqueness::kProven) ++proven;
    if (hull[0].lo() == 0.0 && u != Uniqueness::kUnproven) ++wrong;
  }
  EXPECT_EQ(wrong, 0) << proven << " proven";
}

TEST(NearZero, PredictionHoldsEverySampledMoveAndStaysNonNegative) {
  std::mt19937_64 rng(1316);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int failures = 0;
  for (int trial = 0; trial < scaled(50000); ++trial) {
    DistanceBox r;
    IVector3 c;
    for (int k = 0; k < 3; ++k) {
      const double lo = trial % 3 == 0 ? 0.0 : 3.0 * u(rng);
      r[k] = trial % 5 == 0 ? Interval(lo) : Interval(lo, lo + 3.0 * u(rng));
      const double c0 = trial % 7 == 0 ? (k ? 1.0 : -1.0) : 2.0 * u(rng) - 1.0;
      c[k] = intersect(Interval(c0 - 0.01 * u(rng), c0 + 0.01 * u(rng)), Interval(-1.0, 1.0));
    }
    const double odo = 2.0 * u(rng);
    const Interval delta =
        trial % 4 == 0 ? Interval(odo) : locate_detail::odometry_interval(odo, 0.01);
    const Interval alpha = trial % 2 ? Interval(0.0) : decimal_bound(0.8 * u(rng));
    const DistanceBox p = locate_detail::predict(r, c, delta, alpha);
    for (int k = 0; k < 3; ++k) {
      if (p[k].is_empty() || p[k].lo() < 0.0) ++failures;
      for (int s = 0; s < 30; ++s) {
        const quad rr = r[k].lo() + u(rng) * r[k].width();
        const quad dd = delta.lo() + u(rng) * delta.width();
        const quad cc = c[k].lo() + u(rng) * c[k].width();
        const quad moved = sqrtq(fmaxq(rr * rr + dd * dd - 2 * cc * dd * rr, 0));
        for (const quad v : {moved + alpha.lo(), moved + alpha.hi(), moved}) {
          const quad kept = fmaxq(v, 0);
          if (kept < p[k].lo() || kept > p[k].hi()) ++failures;
        }
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace setloc
