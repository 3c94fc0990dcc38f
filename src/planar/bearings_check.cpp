#include "setloc/planar/bearings_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <string>

#include "setloc/error.hpp"

namespace setloc::planar {

void check_beacons(const Beacons& b, const std::string& where, const FixOptions& options) {
  const auto pair_name = [](std::size_t i, std::size_t j) {
    return "beacons " + std::to_string(i + 1) + " and " + std::to_string(j + 1);
  };
  const auto number = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return std::string(buf);
  };
  for (std::size_t k = 0; k < 3; ++k) {
    if (!std::isfinite(b[k].x) || !std::isfinite(b[k].y)) {
      throw InvalidInput(where, "beacon " + std::to_string(k + 1) + " (" + number(b[k].x) + ", " +
                                    number(b[k].y) + ") has a coordinate that is not finite");
    }
  }
  std::array<double, 3> distance{};  // between beacons 1-2, 1-3, 2-3
  const std::array<std::array<std::size_t, 2>, 3> pairs = {{{0, 1}, {0, 2}, {1, 2}}};
  for (std::size_t p = 0; p < 3; ++p) {
    const auto [i, j] = pairs[p];
    if (b[i].x == b[j].x && b[i].y == b[j].y)
      throw InvalidInput(where, pair_name(i, j) + " coincide");
    distance[p] = std::hypot(b[i].x - b[j].x, b[i].y - b[j].y);
    if (!std::isfinite(distance[p])) {
      throw InvalidInput(where, pair_name(i, j) + " are farther apart than a double can hold");
    }
  }
  const double scale = std::max({distance[0], distance[1], distance[2]});
  if (scale < kMinBeaconScale || scale > kMaxBeaconScale) {
    throw InvalidInput(where, "the largest distance between two beacons is " + number(scale) +
                                  "; it must be between " + number(kMinBeaconScale) + " and " +
                                  number(kMaxBeaconScale) +
                                  " (the solvers compute its sixth power)");
  }
  const double tolerance = options.coincident_tolerance;
  for (std::size_t p = 0; p < 3; ++p) {
    if (distance[p] <= tolerance * scale) {
      const auto [i, j] = pairs[p];
      throw InvalidInput(where, pair_name(i, j) + " are " + number(distance[p]) +
                                    " apart, less than " + number(tolerance) +
                                    " times the largest distance between two beacons (" +
                                    number(scale) + "): they nearly coincide");
    }
  }
}

// Beacon 1's bearing is compared in full (one atan2); for beacons 2 and 3 the angle alpha from
// beacon 1's direction to theirs is the measured beta = lambda_k - lambda_1 or beta + pi, so one
// sign parts them, with no trigonometry: of cos alpha (the dot product) where |cos beta| >=
// sin(pi/4), else of sin alpha (the cross product); either is then at least 0.7 of its bound.
int unseen_bearing(const Beacons& beacons, const Fix& fix, const Bearings& measured) {
  constexpr double pi = std::numbers::pi;
  const double first = bearing_from_fix(beacons, fix, 0);
  if (std::fabs(std::remainder(first - measured[0], 2.0 * pi)) > 0.5 * pi) return 0;
  const double x0 = beacons[0].x - fix.x, y0 = beacons[0].y - fix.y;
  for (int k = 1; k < 3; ++k) {
    const double xk = beacons[k].x - fix.x, yk = beacons[k].y - fix.y;
    double beta = measured[k] - measured[0];  // within (-4 pi, 4 pi) from bearings in (-2 pi, 2 pi)
    if (!(std::fabs(beta) < 4.0 * pi)) beta = std::remainder(beta, 2.0 * pi);  // any others
    while (beta > pi) beta -= 2.0 * pi;
    while (beta <= -pi) beta += 2.0 * pi;
    const double b = std::fabs(beta);
    const bool by_cos = b < 0.25 * pi || b > 0.75 * pi;
    const bool expected_positive = by_cos ? b < 0.5 * pi : beta > 0.0;
    const double actual = by_cos ? x0 * xk + y0 * yk : x0 * yk - y0 * xk;
    if ((actual > 0.0) != expected_positive) return k;
  }
  return -1;
}

}  // namespace setloc::planar
