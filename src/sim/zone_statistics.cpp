#include "setloc/sim/zone_statistics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace setloc::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The statistics of `points` points whose errors with a fix are *with_fix (reordered).
ErrorStatistics summarise(std::size_t points, std::vector<float>* with_fix,
                          double clip_percentile) {
  ErrorStatistics s;
  s.points = points;
  s.no_fix = points - with_fix->size();
  double max = 0.0;
  for (const float e : *with_fix) max = std::max(max, static_cast<double>(e));
  s.max = with_fix->empty() ? kInf : max;
  const auto at_rank = [with_fix](std::size_t rank) {
    if (rank >= with_fix->size()) return kInf;
    const auto nth = with_fix->begin() + static_cast<std::ptrdiff_t>(rank);
    std::nth_element(with_fix->begin(), nth, with_fix->end());
    return static_cast<double>(*nth);
  };
  s.median = at_rank(nearest_rank(50, points));
  s.p95 = at_rank(nearest_rank(95, points));
  s.p99 = at_rank(nearest_rank(99, points));
  s.clip = at_rank(nearest_rank(clip_percentile, with_fix->size()));
  if (!(s.clip > 0.0) || !std::isfinite(s.clip)) {
    s.clip = std::isfinite(s.max) && s.max > 0.0 ? s.max : 1.0;
  }
  return s;
}

}  // namespace

std::size_t nearest_rank(double percentile, std::size_t count) {
  const double r = std::ceil(percentile / 100.0 * static_cast<double>(count));
  return static_cast<std::size_t>(std::max(r, 1.0)) - 1;
}

ErrorStatistics error_statistics(std::span<const float> errors, double clip_percentile) {
  std::vector<float> with_fix;
  with_fix.reserve(errors.size());
  for (const float e : errors) {
    assert(std::isnan(e) || e >= 0.0f);
    if (!std::isnan(e)) with_fix.push_back(e);
  }
  return summarise(errors.size(), &with_fix, clip_percentile);
}

std::array<ErrorStatistics, 3> zone_statistics(std::span<const float> errors,
                                               std::span<const std::uint8_t> zone,
                                               double clip_percentile) {
  assert(zone.size() == errors.size());
  std::array<ErrorStatistics, 3> out;
  out[0] = error_statistics(errors, clip_percentile);
  std::vector<float> with_fix;
  const Zone zones[2] = {kNear, kFar};
  for (int g = 0; g < 2; ++g) {
    with_fix.clear();
    std::size_t points = 0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (zone[i] != zones[g]) continue;
      ++points;
      if (!std::isnan(errors[i])) with_fix.push_back(errors[i]);
    }
    out[g + 1] = summarise(points, &with_fix, clip_percentile);
  }
  return out;
}

}  // namespace setloc::sim
