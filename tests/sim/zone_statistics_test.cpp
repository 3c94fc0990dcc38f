// Order statistics of simulate2d's error maps: known answers, and every statistic
// against a sorted copy (nearest rank, no-fix points ranked above every error).
#include "setloc/sim/zone_statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace setloc::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

std::vector<float> shuffled(std::vector<float> v, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::shuffle(v.begin(), v.end(), rng);
  return v;
}

std::vector<float> one_to(int n) {
  std::vector<float> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), 1.0f);
  return v;
}

// The reference: the p-th percentile read from a sorted copy, NaN as +inf.
double sorted_percentile(std::vector<float> v, double p) {
  std::vector<double> d;
  for (const float e : v) d.push_back(std::isnan(e) ? kInf : e);
  std::sort(d.begin(), d.end());
  if (d.empty()) return kInf;
  const auto k = static_cast<std::size_t>(std::max(std::ceil(p / 100.0 * d.size()), 1.0)) - 1;
  return d[k];
}

TEST(NearestRank, IsTheCeilingOfTheFractionCountedFromOne) {
  EXPECT_EQ(nearest_rank(50, 100), 49u);
  EXPECT_EQ(nearest_rank(50, 101), 50u);
  EXPECT_EQ(nearest_rank(95, 100), 94u);
  EXPECT_EQ(nearest_rank(100, 7), 6u);
  EXPECT_EQ(nearest_rank(0.1, 5), 0u);
  EXPECT_EQ(nearest_rank(50, 1), 0u);
}

TEST(ErrorStatistics, OneToAHundredInAnyOrderHasTheKnownPercentiles) {
  const ErrorStatistics s = error_statistics(shuffled(one_to(100), 1), 99.0);
  EXPECT_EQ(s.points, 100u);
  EXPECT_EQ(s.no_fix, 0u);
  EXPECT_EQ(s.median, 50.0);
  EXPECT_EQ(s.p95, 95.0);
  EXPECT_EQ(s.p99, 99.0);
  EXPECT_EQ(s.max, 100.0);
  EXPECT_EQ(s.clip, 99.0);
}

TEST(ErrorStatistics, NoFixPointsRankAboveEveryErrorButNotInMaxOrClip) {
  std::vector<float> v = one_to(90);
  v.insert(v.end(), 10, kNaNf);
  const ErrorStatistics s = error_statistics(shuffled(v, 2), 99.0);
  EXPECT_EQ(s.points, 100u);
  EXPECT_EQ(s.no_fix, 10u);
  EXPECT_EQ(s.median, 50.0);
  EXPECT_EQ(s.p95, kInf);
  EXPECT_EQ(s.p99, kInf);
  EXPECT_EQ(s.max, 90.0);
  EXPECT_EQ(s.clip, 90.0);  // rank ceil(0.99 * 90) = 90 of the 90 with a fix
}

TEST(ErrorStatistics, NoFixAnywhereGivesInfinitiesAndAUnitClip) {
  const ErrorStatistics none = error_statistics({}, 99.0);
  EXPECT_EQ(none.points, 0u);
  EXPECT_EQ(none.median, kInf);
  EXPECT_EQ(none.max, kInf);
  EXPECT_EQ(none.clip, 1.0);
  const std::vector<float> all_nan(5, kNaNf);
  const ErrorStatistics s = error_statistics(all_nan, 99.0);
  EXPECT_EQ(s.no_fix, 5u);
  EXPECT_EQ(s.median, kInf);
  EXPECT_EQ(s.max, kInf);
  EXPECT_EQ(s.clip, 1.0);
}

TEST(ErrorStatistics, AZeroClipFallsBackToTheMax) {
  std::vector<float> v(99, 0.0f);
  v.push_back(3.0f);
  const ErrorStatistics s = error_statistics(v, 50.0);
  EXPECT_EQ(s.median, 0.0);
  EXPECT_EQ(s.max, 3.0);
  EXPECT_EQ(s.clip, 3.0);
}

TEST(ZoneStatistics, EveryGroupAgreesWithASortedCopyOnSeededMaps) {
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::exponential_distribution<float> error(0.5f);
    std::uniform_int_distribution<int> zone_of(0, 2);
    std::bernoulli_distribution no_fix(0.03);
    const std::size_t n = 1000 + 37 * seed;
    std::vector<float> errors(n);
    std::vector<std::uint8_t> zone(n);
    for (std::size_t i = 0; i < n; ++i) {
      errors[i] = no_fix(rng) ? kNaNf : error(rng);
      zone[i] = static_cast<std::uint8_t>(zone_of(rng));
    }
    const double clip_percentile = 90.0 + seed * 0.5;
    const auto stats = zone_statistics(errors, zone, clip_percentile);
    const int groups[3] = {-1, kNear, kFar};
    for (int g = 0; g < 3; ++g) {
      std::vector<float> members, with_fix;
      for (std::size_t i = 0; i < n; ++i) {
        if (groups[g] >= 0 && zone[i] != groups[g]) continue;
        members.push_back(errors[i]);
        if (!std::isnan(errors[i])) with_fix.push_back(errors[i]);
      }
      const ErrorStatistics& s = stats[g];
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", group " << g);
      EXPECT_EQ(s.points, members.size());
      EXPECT_EQ(s.no_fix, members.size() - with_fix.size());
      EXPECT_EQ(s.median, sorted_percentile(members, 50));
      EXPECT_EQ(s.p95, sorted_percentile(members, 95));
      EXPECT_EQ(s.p99, sorted_percentile(members, 99));
      EXPECT_EQ(s.max, sorted_percentile(with_fix, 100));
      EXPECT_EQ(s.clip, sorted_percentile(with_fix, clip_percentile));
    }
  }
}

}  // namespace
}  // namespace setloc::sim
