// Many beacons, missing and spurious measurements (docs/locate.md, "Many beacons"): the covering
// family of base triples, the pair pruning, the three-beacon engine's answer through the
// many-beacon path, and the truth of seeded sites covered with its matching at every stop.
#include "many_beacons.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "locate_testing.hpp"
#include "setloc/error.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"

namespace setloc {
namespace {

using testing::scaled;

// Every set of M - q measurements holds a base triple, for every M and q the contract allows.
TEST(ManyBeacons, BaseTriplesCoverEverySetOfMMinusQMeasurements) {
  for (int m = 3; m <= 12; ++m) {
    for (int q = 0; q <= m - 3; ++q) {
      const auto triples = locate_detail::base_triples(m, q);
      ASSERT_FALSE(triples.empty());
      for (unsigned mask = 0; mask < (1u << m); ++mask) {
        if (__builtin_popcount(mask) != m - q) continue;
        bool held = false;
        for (const auto& t : triples) {
          held = held || ((mask >> t[0]) & (mask >> t[1]) & (mask >> t[2]) & 1u);
        }
        ASSERT_TRUE(held) << "M " << m << " q " << q << " set " << mask;
      }
    }
  }
  for (int m = 3; m <= 16; ++m) {
    for (int q = 0; q <= m - 3; ++q) {
      const std::size_t first = static_cast<std::size_t>((q + 3) * (q + 2) * (q + 1) / 6);
      EXPECT_LE(locate_detail::base_triples(m, q).size(), first) << m << " " << q;
    }
  }
  EXPECT_EQ(locate_detail::base_triples(3, 0).size(), 1u);
  EXPECT_EQ(locate_detail::base_triples(5, 1).size(), 3u);
  EXPECT_EQ(locate_detail::base_triples(8, 2).size(), 4u);
}

// With up to `line` beacons on one line, which no base takes, every set of M - q measurements
// keeps line + 1 of the first q + line + 1, every triple of which is a base: among line + 1
// distinct beacons three are not collinear.
TEST(ManyBeacons, BaseTriplesWithBeaconsOnALineHoldANonCollinearTripleOfEverySet) {
  for (int m = 4; m <= 12; ++m) {
    for (int q = 0; q <= m - 4; ++q) {
      for (int line = 3; q + line + 1 <= m; ++line) {
        const auto triples = locate_detail::base_triples(m, q, line);
        const int first = q + line + 1;
        EXPECT_EQ(triples.size(), static_cast<std::size_t>(first * (first - 1) * (first - 2) / 6));
        for (unsigned mask = 0; mask < (1u << m); ++mask) {
          if (__builtin_popcount(mask) != m - q) continue;
          const unsigned kept = mask & ((1u << first) - 1u);
          for (int i = 0; i < first; ++i)
            for (int j = i + 1; j < first; ++j)
              for (int k = j + 1; k < first; ++k) {
                if (((kept >> i) & (kept >> j) & (kept >> k) & 1u) == 0) continue;
                const std::array<int, 3> t = {i, j, k};
                ASSERT_NE(std::find(triples.begin(), triples.end(), t), triples.end());
              }
        }
      }
    }
  }
}

// Whether every way the first p measurements may be seen on the site — each of a distinct beacon or
// unmatched, at most q unmatched — leaves a triple of `triples` whose three measurements are
// matched to beacons the table does not call collinear. Counts the ways checked in *ways.
bool every_matching_keeps_a_base(const BeaconLines& lines, int n, int p, int q,
                                 const std::vector<std::array<int, 3>>& triples, long* ways) {
  std::vector<int> beacon(static_cast<std::size_t>(p), -1);
  std::vector<char> used(static_cast<std::size_t>(n), 0);
  const auto based = [&] {
    for (const auto& t : triples) {
      const int a = beacon[t[0]], b = beacon[t[1]], c = beacon[t[2]];
      if (a >= 0 && b >= 0 && c >= 0 && !lines.collinear(a, b, c)) return true;
    }
    return false;
  };
  const auto assign = [&](auto&& self, int i, int unmatched) -> bool {
    if (i == p) {
      ++*ways;
      return based();
    }
    if (unmatched < q) {
      beacon[i] = -1;
      if (!self(self, i + 1, unmatched + 1)) return false;
    }
    for (int k = 0; k < n; ++k) {
      if (used[k]) continue;
      used[k] = 1;
      beacon[i] = k;
      const bool ok = self(self, i + 1, unmatched);
      used[k] = 0;
      if (!ok) return false;
    }
    return true;
  };
  return assign(assign, 0, 0);
}

// Beacons a + s dir (s in `along`) and the others at `off`.
std::vector<Eigen::Vector3d> on_a_line(const Eigen::Vector3d& a, const Eigen::Vector3d& dir,
                                       const std::vector<double>& along,
                                       const std::vector<Eigen::Vector3d>& off) {
  std::vector<Eigen::Vector3d> b;
  for (const double s : along) b.push_back(a + s * dir);
  b.insert(b.end(), off.begin(), off.end());
  return b;
}

using Layout = BeaconLines::Layout;

// On a site whose lines share no beacon (one road of prisms, or both sides of a road), or whose
// lines cross at a beacon, the smaller family of its layout holds a base in every matching of the
// first q + L + 1 measurements, checked against every matching; the family of lines apart does
// not on crossing lines (a measurement two of its triples share, seen as the beacon the lines
// share).
TEST(ManyBeacons, BaseTriplesOfASiteWithLinesApartOrCrossingHoldABaseInEveryMatching) {
  std::mt19937_64 rng(35);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long ways = 0;
  int apart_sites = 0, two_line_sites = 0, crossing_sites = 0;
  for (int trial = 0; trial < scaled(120); ++trial) {
    const int line = 3 + static_cast<int>(rng() % 3);
    const int q = static_cast<int>(rng() % 3);
    // A third of the sites have a second line of 3 to `line` beacons parallel to the first, a
    // third one that crosses it at one of its beacons.
    const int kind = trial % 3;
    const int second = kind > 0 ? 3 + static_cast<int>(rng() % (line - 2)) : 0;
    const int shared = kind == 2 ? 1 : 0;
    const int n = line + second - shared + 1 + static_cast<int>(rng() % 2);
    const int p = q + line + 1;
    const Eigen::Vector3d a(30 * u(rng), 30 * u(rng), 3 * u(rng));
    const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng)).normalized();
    const Eigen::Vector3d across = dir.cross(Eigen::Vector3d(0, 0, 1)).normalized();
    std::vector<double> along;
    for (int k = 0; k < line; ++k) along.push_back(10.0 * k + 5.0 * u(rng) + 1.0);
    std::vector<Eigen::Vector3d> off;
    if (kind == 1) {
      for (int k = 0; k < second; ++k)
        off.push_back(a + 12.0 * across + (10.0 * k + 5.0 * u(rng) + 1.0) * dir);
    } else if (kind == 2) {
      // Through one of the line's beacons, which is the second line's beacon `at2`.
      const Eigen::Vector3d cross = a + along[rng() % line] * dir;
      const Eigen::Vector3d dir2 = (across + 0.8 * u(rng) * dir).normalized();
      const int at2 = static_cast<int>(rng() % second);
      for (int k = 0; k < second; ++k)
        if (k != at2) off.push_back(cross + (10.0 * (k - at2) + 4.0 * u(rng)) * dir2);
    }
    for (int k = line + second - shared; k < n; ++k)
      off.emplace_back(50 * u(rng), 50 * u(rng), 5 + 5 * u(rng));
    const auto b = on_a_line(a, dir, along, off);
    const BeaconLines lines(b);
    ASSERT_EQ(lines.longest(), line) << "trial " << trial;
    const Layout layout = lines.layout();
    apart_sites += layout == Layout::kApart;
    two_line_sites += layout == Layout::kApart && second > 0 && lines.lines().size() == 2;
    crossing_sites += layout == Layout::kCrossing && lines.lines().size() == 2;
    const auto triples = locate_detail::base_triples(p, q, line, layout);
    if (layout != Layout::kTangled) {
      EXPECT_LT(triples.size(), static_cast<std::size_t>(p * (p - 1) * (p - 2) / 6));
    }
    ASSERT_TRUE(every_matching_keeps_a_base(lines, n, p, q, triples, &ways))
        << "trial " << trial << " L " << line << " second " << second << " q " << q << " N " << n;
  }
  EXPECT_GE(apart_sites, scaled(120) * 2 / 3 * 9 / 10);
  EXPECT_GE(two_line_sites, scaled(120) / 3 * 9 / 10);
  EXPECT_GE(crossing_sites, scaled(120) / 3 * 9 / 10);
  EXPECT_GT(ways, 100000);
  // The families named: two triples for M 5 (L 4, q 0) instead of 10, four for M 6 (q 1)
  // instead of 20; three and six where the lines cross.
  EXPECT_EQ(locate_detail::base_triples(5, 0, 4, Layout::kApart).size(), 2u);
  EXPECT_EQ(locate_detail::base_triples(6, 1, 4, Layout::kApart).size(), 4u);
  EXPECT_EQ(locate_detail::base_triples(5, 0, 4, Layout::kCrossing).size(), 3u);
  EXPECT_EQ(locate_detail::base_triples(6, 1, 4, Layout::kCrossing).size(), 6u);

  // Two lines of three through beacon 0 and a line of four (L 4): crossing, and the family of
  // lines apart leaves a matching without a base.
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0), c(40, 40, 5), w(1, 0, 3);
  const std::vector<Eigen::Vector3d> two_lines = {
      Eigen::Vector3d::Zero(), 10 * x, 25 * x, 10 * y, 22 * y, c, c + 3 * w, c + 7 * w, c + 11 * w};
  const BeaconLines lines(two_lines);
  ASSERT_EQ(lines.longest(), 4);
  ASSERT_EQ(lines.layout(), Layout::kCrossing);
  EXPECT_EQ(lines.lines(), (std::vector<std::vector<int>>{{0, 1, 2}, {0, 3, 4}, {5, 6, 7, 8}}));
  for (int q = 0; q <= 2; ++q) {
    const int p = q + 5;
    for (const Layout family : {Layout::kTangled, Layout::kCrossing}) {
      EXPECT_TRUE(every_matching_keeps_a_base(lines, 9, p, q,
                                              locate_detail::base_triples(p, q, 4, family), &ways));
    }
    EXPECT_FALSE(every_matching_keeps_a_base(
        lines, 9, p, q, locate_detail::base_triples(p, q, 4, Layout::kApart), &ways));
  }

  // Three roads: a triangle of lines of four (each corner on two lines) and a star of three
  // lines of four through one beacon, one beacon off them; crossing, and the family holds.
  const Eigen::Vector3d z(0, 0, 1), e(20, 30, 0);
  std::vector<Eigen::Vector3d> triangle = {Eigen::Vector3d::Zero(), 30 * x, e};
  for (const double t : {1.0 / 3, 2.0 / 3}) {
    triangle.push_back(t * 30 * x);
    triangle.push_back(30 * x + t * (e - 30 * x));
    triangle.push_back(e - t * e);
  }
  triangle.push_back(Eigen::Vector3d(10, 10, 8));
  std::vector<Eigen::Vector3d> star = {Eigen::Vector3d::Zero()};
  for (const Eigen::Vector3d& d : {x, Eigen::Vector3d(y), Eigen::Vector3d(x + y + z)})
    for (const double t : {10.0, 21.0, -13.0}) star.push_back(t * d);
  star.push_back(Eigen::Vector3d(25, -30, 6));
  for (const auto& site : {triangle, star}) {
    const BeaconLines three(site);
    ASSERT_EQ(three.layout(), Layout::kCrossing);
    ASSERT_EQ(three.lines().size(), 3u);
    ASSERT_EQ(three.longest(), 4);
    const int n = static_cast<int>(site.size());
    for (int q = 0; q <= 2; ++q) {
      const int p = q + 5;
      EXPECT_TRUE(every_matching_keeps_a_base(
          three, n, p, q, locate_detail::base_triples(p, q, 4, Layout::kCrossing), &ways))
          << n << " beacons, q " << q;
    }
  }
}

// n beacons near a line, each off it by about the collinearity threshold's height; the line through
// *through when given.
std::vector<Eigen::Vector3d> near_a_line(int n, std::mt19937_64& rng,
                                         const Eigen::Vector3d* through = nullptr) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d a =
      through ? *through : Eigen::Vector3d(50 * u(rng), 50 * u(rng), 5 * u(rng));
  const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng)).normalized();
  const Eigen::Vector3d off = dir.cross(Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
  std::vector<Eigen::Vector3d> b;
  for (int k = 0; k < n; ++k)
    b.push_back(a + 40.0 * u(rng) * dir +
                std::ldexp(u(rng), -20 - static_cast<int>(rng() % 12)) * off);
  return b;
}

// The table's layout on the sites the tolerance makes hard: beacons near a line, each off it by
// about the threshold's height. Whatever the layout says, its family holds a base in every
// matching; lines(), when the layout names them, are sets whose every triple is collinear.
TEST(ManyBeacons, TheLayoutOfBeaconsNearALineGivesAFamilyThatHoldsABaseInEveryMatching) {
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long ways = 0;
  // The site b plus one to two beacons off the line: its layout counted in counts[], and checked
  // against every matching unless apart and `sample_apart` false.
  const auto check = [&](std::vector<Eigen::Vector3d> b, int off, int* counts, bool sample_apart,
                         int trial) {
    for (int k = 0; k < off; ++k) b.emplace_back(50 * u(rng), 50 * u(rng), 5 + 5 * u(rng));
    const BeaconLines lines(b);
    const int n = static_cast<int>(b.size()), line = lines.longest();
    if (line < 3 || line >= n - 1) return;  // no line, or too few beacons off it for a base
    ++counts[static_cast<int>(lines.layout())];
    for (const auto& l : lines.lines())
      for (std::size_t i = 0; i < l.size(); ++i)
        for (std::size_t j = i + 1; j < l.size(); ++j)
          for (std::size_t k = j + 1; k < l.size(); ++k)
            ASSERT_TRUE(lines.collinear(l[i], l[j], l[k])) << "trial " << trial;
    if (lines.layout() == Layout::kApart && !sample_apart) return;
    const int q = static_cast<int>(rng() % 2), p = q + line + 1;
    ASSERT_TRUE(every_matching_keeps_a_base(
        lines, n, p, q, locate_detail::base_triples(p, q, line, lines.layout()), &ways))
        << "trial " << trial << " layout " << static_cast<int>(lines.layout());
  };
  int layouts[3] = {0, 0, 0};
  for (int trial = 0; trial < scaled(400); ++trial)
    check(near_a_line(4 + static_cast<int>(rng() % 3), rng), 2, layouts, true, trial);
  // About half the sites are apart and half tangled (a triple decided collinear beside one that is
  // not, by the tolerance): both are checked.
  EXPECT_GT(layouts[static_cast<int>(Layout::kApart)], scaled(400) / 10);
  EXPECT_GT(layouts[static_cast<int>(Layout::kTangled)], scaled(400) / 10);
  EXPECT_GT(ways, 10000);

  // Two such lines of three or four through one beacon and one beacon off them: the tolerance
  // makes some tables crossing, others tangled or apart (one in ten of those checked here).
  int crossing[3] = {0, 0, 0};
  for (int trial = 0; trial < scaled(4000); ++trial) {
    std::vector<Eigen::Vector3d> b = near_a_line(3 + static_cast<int>(rng() % 2), rng);
    const Eigen::Vector3d shared = b[0];
    std::vector<Eigen::Vector3d> second =
        near_a_line(3 + static_cast<int>(rng() % 2), rng, &shared);
    b.insert(b.end(), second.begin() + 1, second.end());
    check(b, 1, crossing, trial % 10 == 0, trial);
  }
  // About half crossing, a quarter tangled, a fifth apart.
  EXPECT_GT(crossing[static_cast<int>(Layout::kCrossing)], scaled(4000) / 4);
  EXPECT_GT(crossing[static_cast<int>(Layout::kTangled)], scaled(4000) / 10);
}

// The families of lines apart and of crossing lines, for every P <= 16 and q the contract allows:
// within every set of P - q of the first P measurements, the triples there join the whole set
// (apart: through shared measurements; crossing: sets that share two measurements merge).
TEST(ManyBeacons, TheFamiliesOfLinesApartAndCrossingJoinEverySetOfPMinusQMeasurements) {
  for (int p = 4; p <= 16; ++p) {
    for (int q = 0; q + 4 <= p; ++q) {
      const int line = p - q - 1;
      for (const Layout layout : {Layout::kApart, Layout::kCrossing}) {
        const auto triples = locate_detail::base_triples(p, q, line, layout);
        ASSERT_FALSE(triples.empty());
        EXPECT_LE(triples.size(), static_cast<std::size_t>(p * (p - 1) * (p - 2) / 6));
        const unsigned need = layout == Layout::kApart ? 1 : 2;  // members shared to join
        for (unsigned mask = 0; mask < (1u << p); ++mask) {
          if (__builtin_popcount(mask) != q) continue;
          // The triples within the set, merged while two share enough members.
          const unsigned set = ~mask & ((1u << p) - 1u);
          std::vector<unsigned> groups;
          for (const auto& t : triples) {
            const unsigned bits = (1u << t[0]) | (1u << t[1]) | (1u << t[2]);
            if ((bits & set) == bits) groups.push_back(bits);
          }
          for (bool joined = true; joined;) {
            joined = false;
            for (std::size_t i = 0; i < groups.size(); ++i)
              for (std::size_t j = i + 1; j < groups.size();) {
                if (static_cast<unsigned>(__builtin_popcount(groups[i] & groups[j])) < need) {
                  ++j;
                  continue;
                }
                groups[i] |= groups[j];
                groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(j));
                joined = true;
              }
          }
          const bool whole = std::find(groups.begin(), groups.end(), set) != groups.end();
          ASSERT_TRUE(whole) << "P " << p << " q " << q << " layout " << static_cast<int>(layout)
                             << " left out " << mask;
        }
      }
    }
  }
}

// Every set of more beacons than BeaconLines::longest() holds a triple the table calls not
// collinear, on sites near its threshold too. The table had decided a triple from each of its
// corners, whose areas round differently: on the thin parallelogram below every triple was
// "collinear" with no line of four, validate() took it and every stop was a wrong "empty".
TEST(ManyBeacons, NoSetOfMoreBeaconsThanTheLongestLineIsAllCollinear) {
  const auto check = [](const std::vector<Eigen::Vector3d>& b) {
    const BeaconLines lines(b);
    const int n = static_cast<int>(b.size()), l = lines.longest();
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      if (__builtin_popcount(mask) != l + 1) continue;
      bool free = false;
      for (int i = 0; i < n && !free; ++i)
        for (int j = i + 1; j < n && !free; ++j)
          for (int k = j + 1; k < n && !free; ++k)
            free = ((mask >> i) & (mask >> j) & (mask >> k) & 1u) && !lines.collinear(i, j, k);
      if (!free) return false;
    }
    return true;
  };
  const std::vector<Eigen::Vector3d> parallelogram = {
      {-34.706913822335451, 3.6637210087880678, -0.6661305682094143},
      {0.63806498068237261, 6.8390331540261347, 0.19184725385945756},
      {4.7398224790679695, 7.2075256853585614, 0.29141496100947867},
      {-30.605156323949856, 4.0322135401204946, -0.56656286105939324}};
  EXPECT_TRUE(check(parallelogram));
  std::mt19937_64 rng(33);
  for (int trial = 0; trial < scaled(2000); ++trial) {
    // Up to eight beacons near a line, each off it by about the threshold's height.
    const int n = 4 + static_cast<int>(rng() % 5);
    ASSERT_TRUE(check(near_a_line(n, rng))) << "trial " << trial;
  }
  // The parallelogram seen exactly from a sensor: refused, or the truth in a candidate.
  Scene s;
  s.beacons = parallelogram;
  s.azimuth_error_arcsec = s.elevation_error_arcsec = 1.0;
  const Eigen::Vector3d sensor(-10.0, -25.0, 1.5);
  Stop st;
  for (const auto& beacon : parallelogram) st.measurements.push_back(direction_of(beacon - sensor));
  s.stops = {st};
  bool refused = false;
  try {
    validate(s);
  } catch (const InvalidInput&) {
    refused = true;
  }
  if (!refused) {
    const LocateResult r = locate(s);
    EXPECT_NE(r.status, LocateStatus::kEmpty) << r.message;
    bool in = false;
    for (const Candidate& c : r.stops.at(0).candidates)
      in = in || contains(c.enclosure.sensor_position, sensor);
    EXPECT_TRUE(in);
  }
}

// The pair pruning never refutes a pair some point realises: 10^5 sampled configurations, with
// point intervals, a bound equal to 0 and the range's own ends among them.
TEST(ManyBeacons, PairReachableNeverRefutesARealisedPair) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double lo = 1.0, hi = 120.0;
  int refuted = 0;
  for (int trial = 0; trial < scaled(100000); ++trial) {
    const double ri = trial % 7 == 0 ? lo : lo + (hi - lo) * u(rng);
    const double rj = trial % 11 == 0 ? hi : lo + (hi - lo) * u(rng);
    const double angle = std::acos(2 * u(rng) - 1);
    const double a = 2 * std::cos(angle);
    const double d2 = ri * ri + rj * rj - a * ri * rj;
    const double wa = trial % 3 == 0 ? 0.0 : 1e-4 * u(rng);  // 0: a point interval
    const Interval ai(a - wa, a + wa);
    const Interval d2i(d2 * (1 - 1e-12), d2 * (1 + 1e-12));
    if (!locate_detail::pair_reachable(ai, d2i, lo, hi)) ++refuted;
  }
  EXPECT_EQ(refuted, 0);
  // And it refutes what no point of the range realises: beacons 300 m apart seen 10 degrees
  // apart from within 120 m, or 0.5 m apart seen at 90 degrees from 1 m or more.
  const double a10 = 2 * std::cos(10.0 * 3.14159265358979 / 180.0);
  EXPECT_FALSE(locate_detail::pair_reachable(Interval(a10), Interval(90000.0), lo, hi));
  EXPECT_FALSE(locate_detail::pair_reachable(Interval(0.0), Interval(0.25), lo, hi));
  EXPECT_TRUE(locate_detail::pair_reachable(Interval(-2.0, 2.0), Interval(100.0), lo, hi));
}

// N = 3, M = 3, q = 0 through the many-beacon path paves the same six associations, each from the
// range box narrowed by its pairs' projections: the same candidates (associations, hulls within
// the paving's resolution) as the three-beacon engine at stop 0, the truth in both.
TEST(ManyBeacons, ThreeBeaconScenesGiveTheThreeBeaconEnginesCandidates) {
  std::mt19937_64 rng(16);
  SimulationOptions o;
  int compared = 0, hypotheses = 0;
  for (int trial = 0; trial < scaled(100); ++trial) {
    const SimulatedScene sim = simulate_scene(o, &rng);
    const LocateResult three = locate(sim.scene);
    const LocateResult many =
        locate_detail::locate_many(sim.scene, LocateOptions{}, std::chrono::steady_clock::now());
    // Every hypothesis of the three-beacon engine (a component holding a P3P root of the measured
    // angles) is one of the many path's: the same matching, hulls meeting within epsilon. Islands
    // of undetermined boxes without a root depend on the bisection grid and may differ.
    const double eps = LocateOptions{}.epsilon;
    for (const Candidate& c : three.stops[0].candidates) {
      if (!c.holds_root) continue;
      bool same = false;
      for (const Candidate& d : many.stops[0].candidates) {
        bool meet = d.matching == c.matching;
        for (int k = 0; k < 3 && meet; ++k) {
          meet = d.distances[k].lo() <= c.r_hull[k].hi() + eps &&
                 c.r_hull[k].lo() <= d.distances[k].hi() + eps;
        }
        same = same || meet;
      }
      EXPECT_TRUE(same) << "trial " << trial << " candidate of " << c.matching[0] << c.matching[1]
                        << c.matching[2] << " r_hull " << c.r_hull[0] << " " << c.r_hull[1] << " "
                        << c.r_hull[2];
      ++hypotheses;
    }
    std::vector<int> truth(sim.association[0].begin(), sim.association[0].end());
    bool in_many = false;
    for (const Candidate& d : many.stops[0].candidates) {
      bool in = d.matching == truth;
      for (int k = 0; k < 3 && in; ++k) in = d.distances[k].contains(sim.r[0][k]);
      in_many = in_many || in;
    }
    EXPECT_TRUE(in_many) << trial;
    ++compared;
  }
  EXPECT_EQ(compared, scaled(100));
  EXPECT_GE(hypotheses, compared);  // at least the truth's in every scene
}

// The truth's candidate (docs/locate.md, "Many beacons", the guarantee): its position box holds the
// true sensor, its distances the true distances to every beacon, it matches every measurement the
// truth matches to the same beacon, and each of the truth's spurious measurements is spurious in it
// too or matched to a beacon the truth leaves unseen (a direction its boxes cannot tell from that
// beacon's: counted in `undecided`).
bool covers(const Candidate& c, const SimulatedSite& sim, int stop, int* undecided = nullptr) {
  const Eigen::Vector3d p = sim.world_T_sensor[stop].translation();
  if (!contains(c.enclosure.sensor_position, p)) return false;
  const auto& truth = sim.matching[stop];
  for (std::size_t k = 0; k < sim.scene.beacons.size(); ++k) {
    if (!c.distances[k].contains((sim.scene.beacons[k] - p).norm())) return false;
    if (truth[k] >= 0 && c.matching[k] != truth[k]) return false;
    if (c.matching[k] >= 0 && truth[k] < 0 &&
        std::find(sim.spurious[stop].begin(), sim.spurious[stop].end(), c.matching[k]) ==
            sim.spurious[stop].end())
      return false;  // an extra match must be of a spurious measurement
  }
  int extra = 0;
  for (const int j : sim.spurious[stop])
    if (std::find(c.spurious.begin(), c.spurious.end(), j) == c.spurious.end()) ++extra;
  if (undecided) *undecided += extra;
  return true;
}

// Whether a candidate of stop `stop` of r covers the truth.
bool covers_stop(const LocateResult& r, const SimulatedSite& sim, int stop) {
  if (static_cast<int>(r.stops.size()) <= stop) return false;
  for (const Candidate& c : r.stops[stop].candidates)
    if (covers(c, sim, stop)) return true;
  return false;
}

// The scene located with bisect (the natural inclusion function); max_boxes 0: the default limit.
LocateResult locate_bisect(const Scene& scene, std::size_t max_boxes = 0) {
  LocateOptions lo;
  lo.method = PavingMethod::kBisect;
  if (max_boxes > 0) lo.max_boxes = max_boxes;
  return locate(scene, lo);
}

struct SiteRun {
  int stops = 0, covered = 0, unique = 0, wrong_unique = 0, incomplete = 0;
  int spurious = 0, undecided = 0;  // the truth's spurious measurements; matched by its candidate
  int unbounded = 0;                // candidates' sensor-position bounds that are NaN
  int apart = 0, crossing = 0;      // sites of each BeaconLines::Layout
  int two_lines = 0;                // sites with two lines, the longest of line_beacons
};

// max_boxes: the box limit of every run (0: the default).
SiteRun run_sites(const SiteOptions& base, int count, std::uint64_t seed, bool vary,
                  std::size_t max_boxes = 0) {
  std::mt19937_64 rng(seed);
  SiteRun out;
  LocateOptions lo;
  lo.all_stops = true;
  if (max_boxes > 0) lo.max_boxes = max_boxes;
  for (int trial = 0; trial < count; ++trial) {
    SiteOptions o = base;
    if (vary) {
      o.beacons = 3 + static_cast<int>(rng() % 18);  // 3 to 20
      o.measured = 3 + static_cast<int>(rng() % std::min(4, o.beacons - 2));
      o.spurious = static_cast<int>(rng() % 3);
      o.outliers = o.spurious;
      // With only three directions sure (q = M - 3) every three measurements of every three
      // beacons are a hypothesis: kept to smaller sites here, so that the suite stays short.
      if (o.measured == 3 && o.spurious > 0) o.beacons = std::min(o.beacons, 8);
      o.tracked = rng() & 1;
      o.angle_errors = rng() & 1 ? ErrorDraw::kAtBound : ErrorDraw::kUniform;
      o.pass_distance = rng() % 5 == 0 ? 0.5 + 2.5 * (rng() % 1000) / 1000.0 : 0.0;
      o.visibility = o.pass_distance > 0 ? 150.0 : 120.0;
    }
    const SimulatedSite sim = simulate_site(o, &rng);
    const BeaconLines site_lines(sim.scene.beacons);
    out.apart += site_lines.layout() == Layout::kApart;
    out.crossing += site_lines.layout() == Layout::kCrossing;
    out.two_lines += site_lines.longest() == o.line_beacons && site_lines.lines().size() == 2;
    const auto t0 = std::chrono::steady_clock::now();
    const LocateResult r = locate(sim.scene, lo);
    if (std::getenv("SETLOC_TEST_VERBOSE")) {
      std::fprintf(
          stderr, "trial %d N %d M %d q %d pass %g tracked %d: %.0f ms %zu evals\n", trial,
          o.beacons, o.measured + o.spurious, sim.scene.outliers, o.pass_distance, int(o.tracked),
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
          r.stats.boxes_evaluated);
    }
    EXPECT_NE(r.status, LocateStatus::kEmpty) << "trial " << trial;
    // A limit reached: the stops listed are still guaranteed supersets (a stop cut short is not
    // listed), so they are checked as those of a complete run.
    if (r.status == LocateStatus::kIncomplete) ++out.incomplete;
    for (std::size_t s = 0; s < r.stops.size(); ++s) {
      ++out.stops;
      // A box whose enclosure is proven empty holds no pose and makes no candidate; no other
      // enclosure has a NaN bound (enclosure.hpp).
      for (const Candidate& c : r.stops[s].candidates)
        for (int i = 0; i < 3; ++i)
          out.unbounded += std::isnan(c.enclosure.sensor_position[i].lo()) ||
                           std::isnan(c.enclosure.sensor_position[i].hi());
      bool in = false;
      for (const Candidate& c : r.stops[s].candidates)
        in = in || covers(c, sim, static_cast<int>(s));
      if (in) {
        ++out.covered;
      } else {
        for (const Candidate& c : r.stops[s].candidates) {
          const Eigen::Vector3d p = sim.world_T_sensor[s].translation();
          std::string why;
          if (!contains(c.enclosure.sensor_position, p)) why += " position";
          for (std::size_t k = 0; k < sim.scene.beacons.size(); ++k) {
            if (!c.distances[k].contains((sim.scene.beacons[k] - p).norm()))
              why += " r" + std::to_string(k);
            if (c.matching[k] >= 0 && c.matching[k] != sim.matching[s][k])
              why += " m" + std::to_string(k);
          }
          for (const int j : sim.spurious[s])
            if (std::find(c.spurious.begin(), c.spurious.end(), j) == c.spurious.end())
              why += " s" + std::to_string(j);
          std::fprintf(stderr, "  candidate parent %d boxes %zu base %d%d%d:%s\n", c.parent,
                       c.boxes, c.base_beacons[0], c.base_beacons[1], c.base_beacons[2],
                       why.c_str());
        }
        std::string truth;
        for (std::size_t k = 0; k < sim.matching[s].size(); ++k)
          truth += " " + std::to_string(sim.matching[s][k]);
        std::fprintf(stderr, "  truth matching%s, %zu stops reported\n", truth.c_str(),
                     r.stops.size());
        ADD_FAILURE() << "trial " << trial << " stop " << s << ": the truth is in no candidate ("
                      << r.stops[s].candidates.size() << " candidates, N " << o.beacons << ", M "
                      << o.measured + o.spurious << ", q " << sim.scene.outliers << ")";
      }
    }
    if (r.status == LocateStatus::kUnique) {
      ++out.unique;
      if (!covers(*r.unique_candidate(), sim, r.pose_stop)) ++out.wrong_unique;
    }
  }
  return out;
}

// LocateOptions::progress: called on the calling thread, with many beacons before each beacon
// triple of a stop, in order, and with three beacons as each stop begins; the run's result is the
// same with it.
TEST(ManyBeacons, ProgressIsReportedStopByStopAndTripleByTriple) {
  std::mt19937_64 rng(31);
  SiteOptions o;
  o.stops = 3;
  const SimulatedSite sim = simulate_site(o, &rng);
  const int n = static_cast<int>(sim.scene.beacons.size());
  const std::size_t triples = static_cast<std::size_t>(n) * (n - 1) * (n - 2) / 6;
  LocateOptions lo;
  lo.threads = 2;
  lo.all_stops = true;
  const LocateResult plain = locate(sim.scene, lo);
  std::vector<LocateProgress> seen;
  const auto caller = std::this_thread::get_id();
  bool other_thread = false;
  lo.progress = [&](const LocateProgress& p) {
    other_thread = other_thread || std::this_thread::get_id() != caller;
    seen.push_back(p);
  };
  const LocateResult r = locate(sim.scene, lo);
  EXPECT_FALSE(other_thread);
  EXPECT_EQ(r.status, plain.status);
  EXPECT_EQ(r.stats.boxes_evaluated, plain.stats.boxes_evaluated);
  ASSERT_EQ(r.stops.size(), plain.stops.size());
  ASSERT_FALSE(seen.empty());
  std::set<int> stops;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const LocateProgress& p = seen[i];
    EXPECT_EQ(p.stops, o.stops);
    EXPECT_EQ(p.total, triples);
    EXPECT_LT(p.done, p.total);
    stops.insert(p.stop);
    if (i == 0) continue;
    const LocateProgress& q = seen[i - 1];
    EXPECT_TRUE(p.stop > q.stop || (p.stop == q.stop && p.done == q.done + 1)) << i;
  }
  EXPECT_EQ(stops.size(), r.stops.size()) << "every stop searched reports";
  EXPECT_EQ(seen.size(), triples * r.stops.size()) << "each triple once (no empty stop rechecked)";

  // Three beacons: once per stop, as it begins.
  SimulationOptions so;
  so.stops = 3;
  std::mt19937_64 rng3(32);
  const SimulatedScene three = simulate_scene(so, &rng3);
  seen.clear();
  const LocateResult r3 = locate(three.scene, lo);
  ASSERT_EQ(seen.size(), r3.stops.size());
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].stop, static_cast<int>(i));
    EXPECT_EQ(seen[i].stops, 3);
    EXPECT_EQ(seen[i].total, 0u);
  }
}

TEST(ManyBeacons, EightBeaconSitesWithASpuriousDirectionCoverTheTruthAtEveryStop) {
  SiteOptions o;
  o.stops = 3;
  const SiteRun r = run_sites(o, scaled(60), 21, false);
  EXPECT_EQ(r.covered, r.stops);
  EXPECT_EQ(r.incomplete, 0);
  EXPECT_EQ(r.wrong_unique, 0);
  EXPECT_EQ(r.undecided, 0);  // no spurious direction taken for a beacon here
  EXPECT_EQ(r.unbounded, 0);
  EXPECT_GE(r.unique, scaled(60) * 9 / 10);  // three stops settle nearly every site
}

// The model noise as the three-beacon engine takes it: a drift of length at most alpha, in any
// direction (the many-beacon engine's box [-alpha, alpha]^3 holds that ball).
TEST(ManyBeacons, SitesWithABallOfModelNoiseCoverTheTruthAtEveryStop) {
  SiteOptions o;
  o.stops = 3;
  o.model_noise = 0.3;
  const SiteRun r = run_sites(o, scaled(40), 23, false);
  EXPECT_EQ(r.covered, r.stops);
  EXPECT_EQ(r.wrong_unique, 0);
  EXPECT_EQ(r.unbounded, 0);
}

TEST(ManyBeacons, MixedSitesTrackedAndUntrackedWithNearPassesCoverTheTruthAtEveryStop) {
  SiteOptions o;
  o.stops = 3;
  const SiteRun r = run_sites(o, scaled(60), 22, true);
  EXPECT_EQ(r.covered, r.stops);
  EXPECT_EQ(r.incomplete, 0);
  // Near a beacon the boxes' directions are degrees wide: a spurious direction half a degree from
  // an unseen beacon may be matched to it. Rare, and never a measurement the truth matches.
  EXPECT_LE(r.undecided * 50, r.spurious + 50);
  EXPECT_EQ(r.unbounded, 0);
  EXPECT_EQ(r.wrong_unique, 0);
}

// Directions of points up to target_error from the beacons (at it on every other measurement):
// the measurements beyond each base triple are checked against the base with their target angles
// too. They were not: sites whose every beacon was measured gave a wrong unique or empty in about
// a third of the scenes at 5 cm, and at 5 mm now and then.
TEST(ManyBeacons, SitesSightedOffTheirBeaconsCoverTheTruthAtEveryStop) {
  for (const double e : {0.05, 0.005}) {
    SiteOptions all_seen;
    all_seen.beacons = all_seen.measured = 5;
    all_seen.spurious = 0;
    all_seen.site_size = 60.0;
    all_seen.stops = 2;
    all_seen.target_error = e;
    SiteOptions spurious;  // eight beacons, four measured and a spurious direction
    spurious.stops = 2;
    spurious.target_error = e;
    for (const SiteOptions& o : {all_seen, spurious}) {
      const SiteRun r = run_sites(o, scaled(30), e == 0.05 ? 27 : 28, false);
      EXPECT_EQ(r.covered, r.stops) << "target_error " << e << ", " << o.beacons << " beacons";
      EXPECT_EQ(r.wrong_unique, 0);
      EXPECT_EQ(r.incomplete, 0);
      EXPECT_EQ(r.unbounded, 0);
    }
  }
}

// The pavings of a base run on several threads when asked to, and the witness test's projections
// are then built by whichever thread needs one first (a thread that finds one being built builds
// its own copy): the result is the one-thread result, candidate for candidate, on line sites
// with target_error (the widest projections) and a spurious direction.
TEST(ManyBeacons, SeveralThreadsGiveTheOneThreadResult) {
  std::mt19937_64 rng(31);
  SiteOptions o;
  o.beacons = 10;
  o.line_beacons = o.second_line_beacons = 4;
  o.measured = 5;
  o.spurious = 1;
  o.stops = 2;
  o.target_error = 0.005;
  int ambiguous = 0;  // first stops of more than one candidate
  for (int trial = 0; trial < std::max(3, scaled(8)); ++trial) {
    const SimulatedSite sim = simulate_site(o, &rng);
    LocateOptions one;
    one.threads = 1;
    one.all_stops = true;
    const LocateResult a = locate(sim.scene, one);
    for (const int threads : {2, 4}) {
      LocateOptions many = one;
      many.threads = threads;
      const LocateResult b = locate(sim.scene, many);
      EXPECT_EQ(a.status, b.status) << trial;
      EXPECT_EQ(a.stats.boxes_evaluated, b.stats.boxes_evaluated) << trial;
      ASSERT_EQ(a.stops.size(), b.stops.size()) << trial;
      for (std::size_t s = 0; s < a.stops.size(); ++s) {
        ASSERT_EQ(a.stops[s].candidates.size(), b.stops[s].candidates.size()) << trial;
        for (std::size_t c = 0; c < a.stops[s].candidates.size(); ++c) {
          const Candidate& x = a.stops[s].candidates[c];
          const Candidate& y = b.stops[s].candidates[c];
          EXPECT_EQ(x.matching, y.matching) << trial;
          EXPECT_EQ(x.boxes, y.boxes) << trial;
          for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(x.r_hull[k].lo(), y.r_hull[k].lo()) << trial;
            EXPECT_EQ(x.r_hull[k].hi(), y.r_hull[k].hi()) << trial;
            EXPECT_EQ(x.enclosure.sensor_position[k].lo(), y.enclosure.sensor_position[k].lo());
            EXPECT_EQ(x.enclosure.sensor_position[k].hi(), y.enclosure.sensor_position[k].hi());
          }
        }
      }
    }
    ambiguous += !a.stops.empty() && a.stops[0].candidates.size() > 1;
  }
  EXPECT_GT(ambiguous, 0);
}

// A site of `beacons`, the first `line` of them on one line, `measured` of them measured at each
// stop and no spurious direction.
SiteOptions line_site(int beacons, int line, int measured) {
  SiteOptions o;
  o.beacons = beacons;
  o.line_beacons = line;
  o.measured = measured;
  o.spurious = 0;
  return o;
}

// `count` sites of `o` run at every stop: the truth covered, no wrong unique, every candidate
// bounded; stops and unique results added to *all.
void run_covered(const SiteOptions& o, int count, std::uint64_t seed, SiteRun* all, int trial) {
  const SiteRun r = run_sites(o, count, seed, false);
  EXPECT_EQ(r.covered, r.stops) << "trial " << trial;
  EXPECT_EQ(r.wrong_unique, 0) << "trial " << trial;
  EXPECT_EQ(r.unbounded, 0) << "trial " << trial;
  all->stops += r.stops;
  all->unique += r.unique;
  all->apart += r.apart;
  all->crossing += r.crossing;
  all->two_lines += r.two_lines;
}

// No candidate of r comes from a base of beacons the table calls collinear (search_stop skips
// those: they span no frame).
void expect_no_collinear_base(const LocateResult& r, const Scene& scene) {
  const BeaconLines lines(scene.beacons);
  for (const StopResult& stop : r.stops)
    for (const Candidate& c : stop.candidates)
      EXPECT_FALSE(lines.collinear(c.base_beacons[0], c.base_beacons[1], c.base_beacons[2]));
}

enum class Lines { kOne, kParallel, kCrossing };

// A site of three stops with a line of three to five beacons, a second line of three to as many
// as the first beside it or across it, and one to four beacons off them; as many measurements as
// the first line holds beacons and one more, and up to one spurious direction.
SiteOptions drawn_line_site(Lines lines, std::mt19937_64& rng) {
  SiteOptions o;
  o.stops = 3;
  o.line_beacons = 3 + static_cast<int>(rng() % 3);
  if (lines != Lines::kOne)
    o.second_line_beacons = 3 + static_cast<int>(rng() % (o.line_beacons - 2));
  o.crossing_lines = lines == Lines::kCrossing;
  const int on_lines = o.line_beacons + o.second_line_beacons - (o.crossing_lines ? 1 : 0);
  o.beacons = on_lines + (lines == Lines::kOne ? 2 + static_cast<int>(rng() % 3)
                                               : 1 + static_cast<int>(rng() % 2));
  o.measured = o.line_beacons + 1;
  o.spurious = static_cast<int>(rng() % 2);
  o.tracked = rng() & 1;
  return o;
}

// Prisms along a road: three to five beacons on one line (no base), the others off it, and more
// measurements than the line holds beacons. The truth at every stop, as on any site, and bisect
// (the natural inclusion function) finds it too at stop 0.
TEST(ManyBeacons, SitesWithBeaconsOnALineCoverTheTruthAtEveryStop) {
  std::mt19937_64 rng(31);
  SiteRun all;
  for (int trial = 0; trial < scaled(6); ++trial)
    run_covered(drawn_line_site(Lines::kOne, rng), 5, rng(), &all, trial);
  EXPECT_GE(all.stops, scaled(6) * 5 * 2);
  EXPECT_GT(all.unique, 0);
  const SiteOptions o = line_site(5, 3, 4);
  for (int trial = 0; trial < scaled(6); ++trial) {
    const SimulatedSite sim = simulate_site(o, &rng);
    const LocateResult r = locate_bisect(sim.scene, 4'000'000);
    ASSERT_FALSE(r.stops.empty()) << r.message;
    EXPECT_TRUE(covers_stop(r, sim, 0)) << trial;
    expect_no_collinear_base(r, sim.scene);
  }
}

// Sites of two lines, side by side or crossing: three sites of each of six drawn sites, at every
// stop, of the layout they are drawn for with two lines; then two lines of four and as few
// measurements as they allow (M = L + 1, q 0), the truth at the first stop. (Bisect, which takes
// no contractor, keeps more than the engine's 200 000 boxes on these sites even at epsilon 0.4.)
void two_line_sites_cover_the_truth(Lines kind, std::uint64_t seed) {
  const bool crossing = kind == Lines::kCrossing;
  const Layout layout = crossing ? Layout::kCrossing : Layout::kApart;
  std::mt19937_64 rng(seed);
  SiteRun all;
  for (int trial = 0; trial < scaled(6); ++trial)
    run_covered(drawn_line_site(kind, rng), 3, rng(), &all, trial);
  EXPECT_EQ(crossing ? all.crossing : all.apart, scaled(6) * 3) << "every site of the layout";
  EXPECT_EQ(all.two_lines, scaled(6) * 3) << "and two lines, the longest of line_beacons";
  EXPECT_GE(all.stops, scaled(6) * 3 * 2);
  EXPECT_GT(all.unique, 0);
  SiteOptions o = line_site(crossing ? 9 : 10, 4, 5);
  o.second_line_beacons = 4;
  o.crossing_lines = crossing;
  o.stops = 1;
  for (int trial = 0; trial < scaled(10); ++trial) {
    const SimulatedSite sim = simulate_site(o, &rng);
    const LocateResult r = locate(sim.scene);
    ASSERT_FALSE(r.stops.empty()) << r.message;
    EXPECT_TRUE(covers_stop(r, sim, 0)) << trial;
    expect_no_collinear_base(r, sim.scene);
    const BeaconLines lines(sim.scene.beacons);
    EXPECT_EQ(lines.layout(), layout);
    EXPECT_EQ(lines.lines().size(), 2u);
  }
}

// Prisms on both sides of a road: two parallel lines of three to five beacons, whose lines share
// no beacon (the family of lines apart), the others off both. The truth at every stop.
TEST(ManyBeacons, SitesWithTwoParallelLinesCoverTheTruthAtEveryStop) {
  two_line_sites_cover_the_truth(Lines::kParallel, 36);
}

// Roads crossing at a prism: two lines of three to five beacons that share one, the others off
// both (the family of crossing lines). The truth at every stop.
TEST(ManyBeacons, SitesWithCrossingLinesCoverTheTruthAtEveryStop) {
  two_line_sites_cover_the_truth(Lines::kCrossing, 38);
}

// Roads crossing at a prism, measured in the order the family of lines apart cannot take: the prism
// both lines hold, then two beacons of each line. Each triple of that family is then of three
// beacons of one line, and only the family of crossing lines holds a base: the truth at the stop,
// with its matching.
TEST(ManyBeacons, CrossingLinesMeasuredFromTheirSharedBeaconCoverTheTruth) {
  using Triples = std::vector<std::array<int, 3>>;
  ASSERT_EQ(locate_detail::base_triples(5, 0, 4, Layout::kApart), (Triples{{0, 1, 2}, {0, 3, 4}}));
  std::mt19937_64 rng(39);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < scaled(10); ++trial) {
    const Eigen::Vector3d x(40 * u(rng), 40 * u(rng), 2.0 + u(rng));
    const double heading = std::numbers::pi * u(rng);
    const double turn = heading + std::numbers::pi * (90.0 + 50.0 * u(rng)) / 180.0;
    const Eigen::Vector3d da(std::cos(heading), std::sin(heading), 0.0);
    const Eigen::Vector3d db(std::cos(turn), std::sin(turn), 0.0);
    // x, a line of four through it (x and 1-3), a line of three (x, 4 and 5), two off both.
    Scene s;
    s.beacons = {x};
    for (int k = 1; k <= 3; ++k) s.beacons.push_back(x + (10.0 * k + 3.0 * u(rng)) * da);
    for (int k = 1; k <= 2; ++k) s.beacons.push_back(x - (10.0 * k + 3.0 * u(rng)) * db);
    for (int k = 0; k < 2; ++k)
      s.beacons.emplace_back(x.x() + 40 * u(rng), x.y() + 40 * u(rng), 6.0 + 3.0 * u(rng));
    const BeaconLines lines(s.beacons);
    ASSERT_EQ(lines.layout(), Layout::kCrossing) << trial;
    ASSERT_EQ(lines.longest(), 4) << trial;
    s.range_min = 1.0;
    s.range_max = 200.0;
    s.azimuth_error_arcsec = s.elevation_error_arcsec = 20.0;
    const Eigen::Vector3d sensor(x.x() + 30 * u(rng), x.y() + 30 * u(rng), 1.5);
    const std::vector<int> measured = {0, 1, 2, 4, 5};  // beacon of each measurement
    Stop st;
    for (const int k : measured) st.measurements.push_back(direction_of(s.beacons[k] - sensor));
    s.stops = {st};
    const LocateResult r = locate(s);
    ASSERT_FALSE(r.stops.empty()) << r.message;
    bool in = false;
    for (const Candidate& c : r.stops[0].candidates) {
      bool same = contains(c.enclosure.sensor_position, sensor);
      for (int j = 0; j < 5 && same; ++j) same = c.matching[measured[j]] == j;
      in = in || same;
    }
    EXPECT_TRUE(in) << "trial " << trial << ": " << r.stops[0].candidates.size() << " candidates";
  }
}

// The measurements of a site in a new order at every stop: those of the line's beacons first, then
// the spurious ones, then the others (the same order at every stop of a tracked site, whose slots
// are the same beacons). The base triples are drawn from the first q + L + 1 measurements: the
// one non-collinear triple among them then holds the last of those.
SimulatedSite line_first(SimulatedSite sim, int line) {
  for (std::size_t stop = 0; stop < sim.scene.stops.size(); ++stop) {
    const int m = static_cast<int>(sim.scene.stops[stop].measurements.size());
    std::vector<int> beacon_of(static_cast<std::size_t>(m), -1);
    for (std::size_t k = 0; k < sim.matching[stop].size(); ++k)
      if (sim.matching[stop][k] >= 0) beacon_of[sim.matching[stop][k]] = static_cast<int>(k);
    const auto rank = [&](int j) { return beacon_of[j] < 0 ? 1 : beacon_of[j] < line ? 0 : 2; };
    std::vector<int> order(static_cast<std::size_t>(m));
    for (int j = 0; j < m; ++j) order[j] = j;
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return rank(a) < rank(b); });
    std::vector<int> new_index(static_cast<std::size_t>(m));
    std::vector<Direction> measurements;
    for (int i = 0; i < m; ++i) {
      new_index[order[i]] = i;
      measurements.push_back(sim.scene.stops[stop].measurements[order[i]]);
    }
    sim.scene.stops[stop].measurements = measurements;
    for (int& j : sim.matching[stop])
      if (j >= 0) j = new_index[j];
    for (int& j : sim.spurious[stop]) j = new_index[j];
  }
  return sim;
}

// More measurements than q + L + 1, the line's beacons and a spurious direction first: the truth
// at every stop, contract and bisect.
TEST(ManyBeacons, SitesWithTheLinesBeaconsMeasuredFirstCoverTheTruth) {
  std::mt19937_64 rng(34);
  SiteOptions o = line_site(8, 4, 6);
  o.spurious = 1;
  o.stops = 2;
  int stops = 0, covered = 0, bisect_covered = 0;
  for (int trial = 0; trial < scaled(8); ++trial) {
    o.tracked = trial % 2 == 0;
    const SimulatedSite sim = line_first(simulate_site(o, &rng), o.line_beacons);
    LocateOptions lo;
    lo.all_stops = true;
    const LocateResult r = locate(sim.scene, lo);
    ASSERT_NE(r.status, LocateStatus::kIncomplete) << r.message;
    for (int s = 0; s < static_cast<int>(r.stops.size()); ++s) {
      ++stops;
      covered += covers_stop(r, sim, s);
    }
    bisect_covered += covers_stop(locate_bisect(sim.scene, 4'000'000), sim, 0);
  }
  EXPECT_EQ(covered, stops);
  EXPECT_EQ(stops, 2 * scaled(8));
  EXPECT_EQ(bisect_covered, scaled(8));
}

// A stop whose measurements may all be of the beacons of one line is refused, naming the stop;
// so is a site whose beacons all lie on one line.
TEST(ManyBeacons, AStopThatMayBeAllOfALinesBeaconsIsRefused) {
  // validate() refuses s at `where` with a message that holds `part`.
  const auto refused = [](const Scene& s, const std::string& where, const std::string& part) {
    try {
      validate(s);
      ADD_FAILURE() << "accepted: " << part;
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.where(), where);
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  std::mt19937_64 rng(32);
  SimulatedSite sim = simulate_site(line_site(7, 4, 5), &rng);
  EXPECT_NO_THROW(validate(sim.scene));
  Scene s = sim.scene;
  s.stops[0].measurements.pop_back();  // 4 measurements may be the line's 4 beacons
  refused(s, "stops[0].measurements",
          "4 measurements, of which up to q = 0 spurious, may all be of beacons 0, 1, 2 and 3, "
          "which lie on one line: their poses are a circle about it, not a point; a stop of this "
          "site needs at least q + 4 + 1 = 5 measurements");
  s = sim.scene;
  s.outliers = 1;  // five measurements, one of them perhaps spurious: four left
  refused(s, "stops[0].measurements", "at least q + 4 + 1 = 6 measurements");
  s.beacons.resize(4);  // the line alone
  refused(s, "beacons", "beacons 0, 1 and 2 are collinear, as are all 4 beacons");
  // A line that no stop can outnumber: q + L + 1 above the 16 measurements a stop may have.
  s = sim.scene;
  s.beacons.clear();
  for (int k = 0; k < 16; ++k) s.beacons.emplace_back(10.0 * k, 0.0, 1.0);
  s.beacons.emplace_back(5.0, 50.0, 2.0);
  refused(s, "beacons",
          "a stop would need q + 16 + 1 = 17 measurements at every stop, more than the 16 "
          "supported");
}

// A box limit that cuts a stop short never leaves a listed stop without the truth: stop 0 cut
// short is not listed (its base triples not yet paved may hold the pose), nor is a later one.
TEST(ManyBeacons, EveryStopListedUnderABoxLimitCoversTheTruth) {
  SiteOptions o;
  o.stops = 3;
  int incomplete = 0, unlisted = 0;
  for (const std::size_t limit : {1u, 30u, 300u, 1000u, 3000u, 10000u, 30000u}) {
    const SiteRun r = run_sites(o, scaled(12), 26, true, limit);
    EXPECT_EQ(r.covered, r.stops) << "limit " << limit;
    EXPECT_EQ(r.unbounded, 0) << "limit " << limit;
    EXPECT_EQ(r.wrong_unique, 0) << "limit " << limit;
    incomplete += r.incomplete;
    unlisted += r.incomplete > 0 && r.stops < 3 * scaled(12);
  }
  EXPECT_GT(incomplete, 0);  // the limits did cut runs short
  EXPECT_GT(unlisted, 0);
}

// Bisect (the natural inclusion function) covers the same truths, and an empty contract stop is
// checked with it before "empty" is reported.
TEST(ManyBeacons, BisectAgreesAndAContradictionIsCheckedBeforeEmpty) {
  std::mt19937_64 rng(23);
  SiteOptions o;
  o.beacons = 6;
  o.measured = 4;
  o.spurious = 1;
  for (int trial = 0; trial < scaled(10); ++trial) {
    const SimulatedSite sim = simulate_site(o, &rng);
    EXPECT_TRUE(covers_stop(locate_bisect(sim.scene), sim, 0)) << trial;
  }
  // Five directions within a hundredth of a degree and q = 0: no five beacons line up so, and
  // the empty answer is paved again with bisect before it is reported.
  SimulatedSite sim = simulate_site(o, &rng);
  sim.scene.outliers = 0;
  for (std::size_t j = 0; j < sim.scene.stops[0].measurements.size(); ++j) {
    sim.scene.stops[0].measurements[j] = {10.0 + 0.002 * static_cast<double>(j), 5.0};
  }
  const LocateResult r = locate(sim.scene);
  EXPECT_EQ(r.status, LocateStatus::kEmpty);
  EXPECT_EQ(r.stats.empty_rechecked, 1u);
  EXPECT_EQ(r.stats.empty_overturned, 0u);
}

// Limits turn into "incomplete", never into a crash or an unbounded run.
TEST(ManyBeacons, ABoxLimitGivesIncomplete) {
  std::mt19937_64 rng(24);
  SiteOptions o;
  const SimulatedSite sim = simulate_site(o, &rng);
  LocateOptions lo;
  lo.max_boxes = 50;
  const LocateResult r = locate(sim.scene, lo);
  EXPECT_EQ(r.status, LocateStatus::kIncomplete);
  EXPECT_FALSE(r.message.empty());
}

// Beacons three to a ray on eight rays from the sensor, standing still: each direction may be
// any of its ray's three beacons, 3^8 = 6 561 candidates a stop.
Scene rays_scene() {
  Scene scene;
  const Eigen::Vector3d sensor(100.0, 100.0, 2.0);
  Stop stop;
  for (int ray = 0; ray < 8; ++ray) {
    const double az = (45.0 * ray + 7.0) * std::numbers::pi / 180.0;
    const double el = (2.0 + 6.0 * (ray % 3)) * std::numbers::pi / 180.0;
    const Eigen::Vector3d u(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    const Eigen::Vector3d across(-std::sin(az), std::cos(az), 0.0);
    for (int k = 0; k < 3; ++k) {
      const double off = 0.0005 * (k + 1) * (k % 2 == 1 ? 1.0 : -1.0);
      scene.beacons.push_back(sensor + (20.0 + 15.0 * k) * u + off * across);
    }
    stop.measurements.push_back({(45.0 * ray + 7.0), 2.0 + 6.0 * (ray % 3)});
  }
  scene.range_min = 1.0;
  scene.range_max = 120.0;
  scene.azimuth_error_arcsec = scene.elevation_error_arcsec = 20.0;
  scene.odometry_error = 0.01;
  scene.tracked = false;
  scene.stops = {stop, stop};
  scene.stops[1].odometry = 0.0;
  return scene;
}

// A result that would hold more than the candidate limit is incomplete, with the stops before it
// (30 such stops took 3.5 GB, and a memory limit in the middle of building the result aborted
// the process).
TEST(ManyBeacons, TooManyCandidatesForAResultCutTheRunShort) {
  LocateOptions o;
  o.threads = 1;
  o.all_stops = true;
  const LocateResult r = locate(rays_scene(), o);
  ASSERT_EQ(r.stops.size(), 1u) << r.message;
  EXPECT_EQ(r.stops[0].candidates.size(), 6561u);
  EXPECT_EQ(r.status, LocateStatus::kIncomplete);
  EXPECT_NE(r.message.find("the limit of 10000 candidates in the result was reached during stop 1 "
                           "(not reported)"),
            std::string::npos)
      << r.message;
}

// The boxes a stop keeps, once per matching, are bounded as well (by max_boxes when it is below
// the fixed limit): past it the stop is incomplete and not listed, and the message says how many
// matchings a box had, which is why (here 3^5 = 243 for the five measurements beyond a base).
TEST(ManyBeacons, TooManyBoxesKeptWithTheirMatchingsCutTheStopShort) {
  LocateOptions o;
  o.threads = 1;
  o.all_stops = true;
  o.max_boxes = 3000;
  const LocateResult r = locate(rays_scene(), o);
  EXPECT_EQ(r.status, LocateStatus::kIncomplete);
  EXPECT_TRUE(r.stops.empty());
  EXPECT_LT(r.stats.boxes_evaluated, 3000u);  // the evaluations did not stop it
  EXPECT_NE(r.message.find("the limit on boxes kept with their matchings (3000) was reached ("),
            std::string::npos)
      << r.message;
  // At most 3^5 matchings a box; the boxes kept times their mean passes the limit.
  std::size_t boxes = 0, mean = 0;
  const std::size_t at = r.message.find("was reached (");
  ASSERT_NE(at, std::string::npos) << r.message;
  ASSERT_EQ(std::sscanf(r.message.c_str() + at, "was reached (%zu boxes, %zu matchings each",
                        &boxes, &mean),
            2)
      << r.message;
  EXPECT_LE(mean, 243u);
  EXPECT_GE(mean, 200u);
  EXPECT_GT((boxes + 1) * mean, 3000u) << r.message;
  EXPECT_NE(r.message.find("matchings each on average) during stop 0 (not reported)"),
            std::string::npos)
      << r.message;
}

// Bad scenes name the JSON path.
TEST(ManyBeacons, BadScenesNameTheirPath) {
  std::mt19937_64 rng(25);
  SiteOptions o;
  const SimulatedSite sim = simulate_site(o, &rng);
  auto where = [](Scene s) {
    try {
      validate(s);
    } catch (const InvalidInput& e) {
      return e.where();
    }
    return std::string("(valid)");
  };
  EXPECT_EQ(where(sim.scene), "(valid)");
  Scene s = sim.scene;
  s.outliers = -1;
  EXPECT_EQ(where(s), "outliers");
  s = sim.scene;
  s.outliers = static_cast<int>(s.stops[0].measurements.size()) - 2;
  EXPECT_EQ(where(s), "outliers");
  s = sim.scene;
  s.beacons.resize(2);
  EXPECT_EQ(where(s), "beacons");
  s = sim.scene;
  s.beacons[3] = s.beacons[1];
  EXPECT_EQ(where(s), "beacons[3]");
  s = sim.scene;
  s.beacons[2] = 0.5 * (s.beacons[0] + s.beacons[1]);
  // Three beacons on a line are no base: five measurements with q = 1 leave four, more than the
  // line holds; with q = 2 three, which may all be the line's.
  EXPECT_EQ(where(s), "(valid)");
  s.outliers = 2;
  EXPECT_EQ(where(s), "stops[0].measurements");
  s = sim.scene;
  s.stops[0].measurements.resize(kMaxMeasurements + 1, s.stops[0].measurements[0]);
  EXPECT_EQ(where(s), "stops[0].measurements");
  s = sim.scene;
  s.stops[0].measurements.resize(2);
  EXPECT_EQ(where(s), "stops[0].measurements");
  s = sim.scene;
  s.stops[0].measurements[4].azimuth_deg = NAN;
  EXPECT_EQ(where(s), "stops[0].measurements[4].azimuth_deg");
  s = sim.scene;
  s.beacons[5].z() = INFINITY;
  EXPECT_EQ(where(s), "beacons[5][2]");
  s = sim.scene;
  s.beacon_error = {0.1, 0.1};
  EXPECT_EQ(where(s), "beacon_error");
  s.beacon_error = {0.1};  // the scene file's single number is the file's; here one per beacon
  try {
    validate(s);
    ADD_FAILURE() << "one bound for " << s.beacons.size() << " beacons was taken";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("numbers (one per beacon) or none, got 1"),
              std::string::npos)
        << e.what();
  }
  s = sim.scene;
  while (static_cast<int>(s.beacons.size()) <= kMaxBeacons) {
    const double k = static_cast<double>(s.beacons.size());
    s.beacons.emplace_back(300.0 + 7.0 * k, 0.1 * k * k, 0.5 * k);  // on a parabola: none collinear
  }
  EXPECT_EQ(where(s), "beacons");
  try {
    validate(s);
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("64"), std::string::npos) << e.what();
  }
}

// Four sure measurements of three beacons (M - q > N) cannot be of distinct beacons: the stop is
// empty, and the recheck with the natural inclusion function says so too.
TEST(ManyBeacons, MoreSureMeasurementsThanBeaconsIsProvenEmpty) {
  std::mt19937_64 rng(31);
  SiteOptions o;
  o.beacons = 3;
  o.measured = 3;
  o.spurious = 0;
  o.outliers = 0;
  const SimulatedSite sim = simulate_site(o, &rng);
  Scene s = sim.scene;
  s.stops.resize(1);
  s.stops[0].measurements.push_back(s.stops[0].measurements[0]);
  s.stops[0].measurements.back().azimuth_deg += 40.0;
  ASSERT_EQ(s.stops[0].measurements.size(), 4u);
  s.outliers = 0;
  LocateResult r = locate(s, LocateOptions{});
  EXPECT_EQ(r.status, LocateStatus::kEmpty);
  EXPECT_EQ(r.stats.empty_rechecked, 1u);
  EXPECT_EQ(r.stats.empty_overturned, 0u);
  s.outliers = 1;  // one of the four may be of no beacon: the truth is found again
  r = locate(s, LocateOptions{});
  ASSERT_FALSE(r.stops.empty());
  bool in = false;
  for (const Candidate& c : r.stops[0].candidates) in = in || covers(c, sim, 0);
  EXPECT_TRUE(in);
}

}  // namespace
}  // namespace setloc
