// Order statistics of a map of errors (>= 0; NaN where there was no fix), by
// nearest rank: the p-th percentile of n values is the value of rank
// max(ceil(p n / 100), 1) in ascending order, a no-fix point ranking above
// every error (so a percentile that falls among them is +inf).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace setloc::sim {

// Where a point lies relative to the singular set (singular_set.hpp): near =
// within kNearFraction * side, far = beyond kFarFraction * side.
enum Zone : std::uint8_t { kBetween = 0, kNear = 1, kFar = 2 };
inline constexpr double kNearFraction = 0.02;
inline constexpr double kFarFraction = 0.10;

struct ErrorStatistics {
  std::size_t points = 0;
  std::size_t no_fix = 0;
  double median = 0, p95 = 0, p99 = 0;  // over all points; +inf among the no-fix ones
  double max = 0;                       // over the points with a fix; +inf if there is none
  double clip = 0;  // the clip percentile over the points with a fix; if that is not
                    // positive and finite, max, or 1 if max is not either
};

// The 0-based rank of the p-th percentile (0 < p <= 100) of `count` values.
std::size_t nearest_rank(double percentile, std::size_t count);

ErrorStatistics error_statistics(std::span<const float> errors, double clip_percentile);

// The statistics over all points, over the kNear points and over the kFar
// points; zone[i] is the Zone of errors[i].
std::array<ErrorStatistics, 3> zone_statistics(std::span<const float> errors,
                                               std::span<const std::uint8_t> zone,
                                               double clip_percentile);

}  // namespace setloc::sim
