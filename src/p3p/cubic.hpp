// The real roots of a monic cubic, for P3P's pencil of conics (private to src/p3p).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace setloc::p3p_detail {

// Newton on the cubic stops at |f| below this many ulps of the sum of its terms' magnitudes.
constexpr double kCubicRounding = 4.0 * std::numeric_limits<double>::epsilon();
constexpr int kMaxCubicSteps = 3;

// ∛x to a few ulps: dividing the bits of |x| by three (and restoring the exponent bias) guesses
// within 6%, then three steps of Halley's iteration (cubic convergence). Cheaper than libm's
// cbrt, and the cubic's root is polished anyway; cbrt is kept where y³ could overflow.
inline double cube_root(double x) {
  const double t = std::abs(x);
  if (!(t > 1e-300 && t < 1e300)) return std::cbrt(x);
  constexpr std::uint64_t kBias = (1023ull - 1023ull / 3) << 52;
  double y = std::bit_cast<double>(std::bit_cast<std::uint64_t>(t) / 3 + kBias);
  for (int i = 0; i < 3; ++i) {
    const double y3 = y * y * y;
    y *= (y3 + 2.0 * t) / (2.0 * y3 + t);
  }
  return std::copysign(y, x);
}

inline double cubic(double a, double b, double c, double x) { return ((x + a) * x + b) * x + c; }

// Real roots of x³ + a x² + b x + c (Cardano / Viète, then Newton). Returns 1 or 3.
inline int real_cubic_roots(double a, double b, double c, std::array<double, 3>* roots) {
  const double a3 = a / 3.0;
  // x = y - a/3 gives y³ + p y + q.
  const double p = b - a * a3;
  const double q = c - a3 * b + 2.0 * a3 * a3 * a3;
  const double h = 0.25 * q * q + p * p * p / 27.0;
  int n = 0;
  if (h > 0.0) {
    const double u = cube_root(-0.5 * q - std::copysign(std::sqrt(h), q));
    (*roots)[n++] = (u != 0.0 ? u - p / (3.0 * u) : 0.0) - a3;
  } else {
    const double r = std::sqrt(std::max(0.0, -p / 3.0));
    double y0 = 0.0;
    if (r > 0.0) {
      const double cos_phi = std::clamp(-0.5 * q / (r * r * r), -1.0, 1.0);
      y0 = 2.0 * r * std::cos(std::acos(cos_phi) / 3.0);  // the largest root
    }
    // Deflation: y³ + p y + q = (y - y0)(y² + y0 y + y0² + p).
    const double disc = std::max(0.0, -3.0 * y0 * y0 - 4.0 * p);
    const double s = -0.5 * (y0 + std::sqrt(disc));  // y0 >= 0: no cancellation
    (*roots)[n++] = y0 - a3;
    (*roots)[n++] = s - a3;
    (*roots)[n++] = (s != 0.0 ? (y0 * y0 + p) / s : 0.0) - a3;
  }
  // Newton until f(x) is at the rounding level of its terms (the closed form usually is).
  for (int i = 0; i < n; ++i) {
    double& x = (*roots)[i];
    double f = cubic(a, b, c, x);
    for (int step = 0; step < kMaxCubicSteps; ++step) {
      const double ax = std::abs(x);
      const double terms = ((ax + std::abs(a)) * ax + std::abs(b)) * ax + std::abs(c);
      if (!(std::abs(f) > kCubicRounding * terms)) break;
      const double df = (3.0 * x + 2.0 * a) * x + b;
      if (df == 0.0) break;
      const double xn = x - f / df;
      const double fn = cubic(a, b, c, xn);
      if (!(std::abs(fn) < std::abs(f))) break;
      x = xn;
      f = fn;
    }
  }
  return n;
}

}  // namespace setloc::p3p_detail
