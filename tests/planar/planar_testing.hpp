// Scenes, exact bearings and error measures shared by the planar tests.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "setloc/planar/covariance.hpp"
#include "setloc/planar/fix.hpp"
#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"

namespace setloc::planar::testing {

inline constexpr double kPi = std::numbers::pi;

struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

using Solver = Fix (*)(const Beacons&, const Bearings&, const FixOptions&);

struct NamedSolver {
  const char* name;
  Solver solve;
};

inline const std::array<NamedSolver, 3> kSolvers = {
    {{"Ggt", &ggt}, {"GgtReference", &ggt_reference}, {"Total", &total}}};

// The five beacon configurations of Esteves, Carvalho & Couto 2006, Section IV, in a 100 x 100
// square (its positions are not in the text). The collinear ones lie on the
// line y = 20 + 0.75 (x - 10), exactly representable.
struct Configuration {
  const char* name;
  Beacons beacons;
  bool collinear;
};

inline const std::array<Configuration, 5> kConfigurations = {{
    {"NonCollinearCounterclockwise", {{{20.0, 20.0}, {80.0, 30.0}, {50.0, 80.0}}}, false},
    {"NonCollinearClockwise", {{{20.0, 20.0}, {50.0, 80.0}, {80.0, 30.0}}}, false},
    {"CollinearBeacon1InTheMiddle", {{{50.0, 50.0}, {10.0, 20.0}, {90.0, 80.0}}}, true},
    {"CollinearBeacon3InTheMiddle", {{{10.0, 20.0}, {90.0, 80.0}, {50.0, 50.0}}}, true},
    {"CollinearBeacon2InTheMiddle", {{{10.0, 20.0}, {50.0, 50.0}, {90.0, 80.0}}}, true},
}};

// lambda_i = atan2(y_i - y, x_i - x) - theta, left unwrapped on purpose.
inline Bearings exact_bearings(const Beacons& b, const Pose& p) {
  Bearings z{};
  for (int i = 0; i < 3; ++i) z[i] = std::atan2(b[i].y - p.y, b[i].x - p.x) - p.theta;
  return z;
}

inline double distance(const Point2& a, const Point2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

inline double scene_scale(const Beacons& b) {
  return std::max({distance(b[0], b[1]), distance(b[1], b[2]), distance(b[2], b[0])});
}

inline double distance_to_nearest_beacon(const Beacons& b, double x, double y) {
  return std::min({distance(b[0], {x, y}), distance(b[1], {x, y}), distance(b[2], {x, y})});
}

inline double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

struct Circle {
  Point2 centre;
  double radius;
};

inline Circle circumcircle(const Beacons& b) {
  const double ax = b[1].x - b[0].x, ay = b[1].y - b[0].y;
  const double cx = b[2].x - b[0].x, cy = b[2].y - b[0].y;
  const double d = 2.0 * (ax * cy - ay * cx);
  const double a2 = ax * ax + ay * ay, c2 = cx * cx + cy * cy;
  const double ux = (cy * a2 - ay * c2) / d;
  const double uy = (ax * c2 - cx * a2) / d;
  return {{b[0].x + ux, b[0].y + uy}, std::hypot(ux, uy)};
}

// Distance to where no fix exists: the circle through non-collinear beacons,
// or the line of collinear ones.
inline double distance_to_singular_set(const Configuration& c, double x, double y) {
  const Beacons& b = c.beacons;
  if (c.collinear) return std::fabs(cross(b[0], b[1], {x, y})) / distance(b[0], b[1]);
  const Circle k = circumcircle(b);
  return std::fabs(distance(k.centre, {x, y}) - k.radius);
}

inline double angle_error(double a, double b) { return std::fabs(wrap_angle(a - b)); }

inline double position_error(const Fix& f, const Pose& p) {
  return std::hypot(f.x - p.x, f.y - p.y);
}

inline bool all_finite(const Fix& f) {
  return std::isfinite(f.x) && std::isfinite(f.y) && std::isfinite(f.theta) &&
         std::isfinite(f.reliability);
}

// First-order gains of the fix per radian of bearing error (largest singular
// values of the position and heading rows of H^-1), infinite where singular.
struct Gains {
  double position = std::numeric_limits<double>::infinity();  // length / rad
  double heading = std::numeric_limits<double>::infinity();   // rad / rad
};

inline Gains gains(const Beacons& b, double x, double y) {
  const auto c = fix_covariance(b, x, y, 1.0);
  if (!c) return {};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c->topLeftCorner<2, 2>());
  return {std::sqrt(es.eigenvalues().maxCoeff()), std::sqrt((*c)(2, 2))};
}

inline Pose random_pose(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> coord(lo, hi);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  Pose p;
  p.x = coord(rng);
  p.y = coord(rng);
  p.theta = heading(rng);
  return p;
}

// Adds a random whole number of turns to each bearing: inputs are any reals.
inline Bearings add_turns(Bearings z, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> turns(-3, 3);
  for (double& v : z) v += 2.0 * kPi * turns(rng);
  return z;
}

inline Bearings rounded_to_degrees(const Bearings& z) {
  Bearings r{};
  for (int i = 0; i < 3; ++i) {
    double d = std::round(rad_to_deg(wrap_angle(z[i])));
    if (d < 0.0) d += 360.0;
    r[i] = deg_to_rad(d);
  }
  return r;
}

}  // namespace setloc::planar::testing
