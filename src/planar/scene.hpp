// Input checks and results the planar solvers share (private, not installed).
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <string>

#include "fast_trig.hpp"
#include "setloc/error.hpp"
#include "setloc/planar/fix.hpp"

// The fast solvers are compiled twice on x86-64, for the baseline (SSE2) and
// for AVX2, and the loader picks the clone the CPU runs (GNU ifunc). AVX2
// brings the three-operand VEX encoding, which drops about a fifth of the
// instructions (register copies) from a fix. Not FMA: -ffp-contract=off holds
// in both clones, so both compute the same operations, rounded the same way.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__) && !defined(SETLOC_NO_CLONES)
#define SETLOC_PLANAR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SETLOC_PLANAR_CLONES
#endif

namespace setloc::planar::detail {

inline double squared_distance(const Point2& a, const Point2& b) {
  const double dx = a.x - b.x;
  const double dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// The squared scene scale S^2 (largest squared distance between two beacons),
// or 0 when the input is kInvalid: a coordinate or bearing not finite, or two
// beacons closer than options.coincident_tolerance * S (S = 0 included).
inline double checked_scale_squared(const Beacons& b, const Bearings& z,
                                    const FixOptions& options) {
  const double d12 = squared_distance(b[0], b[1]);
  const double d23 = squared_distance(b[1], b[2]);
  const double d31 = squared_distance(b[2], b[0]);
  // A coordinate that is not finite (or differences that overflow) leaves a
  // squared distance that is not; v - v is NaN exactly for v not finite. The
  // distances are >= 0, so the sum is finite exactly when every term is.
  if (!std::isfinite(d12 + d23 + d31 + ((z[0] - z[0]) + (z[1] - z[1]) + (z[2] - z[2])))) {
    return 0.0;
  }
  // Ternaries, not std::fmax/fmin: those are libm calls at this ISA level.
  const double d_max = d12 > d23 ? d12 : d23;
  const double s2 = d_max > d31 ? d_max : d31;
  const double d_min = d12 < d23 ? d12 : d23;
  const double closest = d_min < d31 ? d_min : d31;
  const double t = options.coincident_tolerance;
  return closest > t * t * s2 ? s2 : 0.0;
}

inline bool near_a_beacon(const Beacons& b, double x, double y, double scale2,
                          const FixOptions& options) {
  const double limit = options.beacon_tolerance * options.beacon_tolerance * scale2;
  const Point2 p{x, y};
  return squared_distance(p, b[0]) <= limit || squared_distance(p, b[1]) <= limit ||
         squared_distance(p, b[2]) <= limit;
}

inline Fix no_fix(FixStatus status) {
  Fix fix;
  fix.status = status;
  return fix;
}

// The last word on a computed fix: kSingular on a beacon, or if anything is
// not finite after all (never reached when the W test has passed, kept so that
// no NaN can leave a solver).
inline Fix finish(const Beacons& b, double scale2, const FixOptions& options, double x, double y,
                  double theta, double reliability) {
  if (!std::isfinite((x - x) + (y - y) + (theta - theta) + (reliability - reliability)) ||
      near_a_beacon(b, x, y, scale2, options)) {
    return no_fix(FixStatus::kSingular);
  }
  Fix fix;
  fix.status = FixStatus::kOk;
  fix.x = x;
  fix.y = y;
  fix.theta = wrap_angle(theta);
  fix.reliability = reliability;
  return fix;
}

using Solver = Fix (*)(const Beacons&, const Bearings&, const FixOptions&);

#if defined(__GNUC__)
// Four fixes in the lanes of a vector, and the lanes (ok) that took the fast
// path so far, whose values are bit for bit those of the scalar solver.
struct FixLanes {
  Double4 x, y, theta, reliability;
  Int4 ok;
};

// finish() in lanes: a lane stays ok where finish() would return kOk by its
// fast path (theta within 3 pi, wrapped by two compares), and gets the
// wrapped theta; the lanes it clears go back to the scalar solver.
SETLOC_HOT_INLINE void finish_lanes(const Beacons& b, double scale2, const FixOptions& options,
                                    FixLanes* f) {
  const Double4 nan_if_not_finite =
      (f->x - f->x) + (f->y - f->y) + (f->theta - f->theta) + (f->reliability - f->reliability);
  f->ok &= nan_if_not_finite == 0.0;
  const double limit = options.beacon_tolerance * options.beacon_tolerance * scale2;
  for (const Point2& beacon : b) {
    const Double4 dx = f->x - beacon.x;
    const Double4 dy = f->y - beacon.y;
    f->ok &= dx * dx + dy * dy > limit;
  }
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const Double4 a = f->theta;
  f->ok &= abs_lanes<Double4, Int4>(a) < 3.0 * kPi;
  const Double4 once = select(a > kPi, a - kTwoPi, a);
  f->theta = select(once <= -kPi, once + kTwoPi, once);
}
#endif

// fixes[n] = solve(b, z[n], options) for every n, four at a time by
// lanes(b, scale2, options, z0, z1, z2) -> FixLanes where the vector
// extensions exist; the lanes it does not keep, and the last z.size() % 4,
// are solved by solve itself.
template <class Lanes>
SETLOC_HOT_INLINE void solve_in_lanes(const Beacons& b, std::span<const Bearings> z,
                                      std::span<Fix> fixes, const FixOptions& options, Solver solve,
                                      Lanes lanes) {
  if (fixes.size() != z.size()) {
    throw InvalidInput("fixes", "room for " + std::to_string(fixes.size()) + " fixes, but " +
                                    std::to_string(z.size()) + " bearing triples");
  }
  std::size_t n = 0;
#if defined(__GNUC__)
  // The beacons' part of checked_scale_squared: with finite bearings (every
  // lane kept has them), the same value.
  const double scale2 = checked_scale_squared(b, Bearings{}, options);
  if (scale2 != 0.0) {
    for (; n + 4 <= z.size(); n += 4) {
      const Bearings* zn = &z[n];
      const Double4 z0 = {zn[0][0], zn[1][0], zn[2][0], zn[3][0]};
      const Double4 z1 = {zn[0][1], zn[1][1], zn[2][1], zn[3][1]};
      const Double4 z2 = {zn[0][2], zn[1][2], zn[2][2], zn[3][2]};
      FixLanes f = lanes(b, scale2, options, z0, z1, z2);
      finish_lanes(b, scale2, options, &f);
      for (int k = 0; k < 4; ++k) {
        Fix& out = fixes[n + k];
        if (f.ok[k] != 0) {
          out.status = FixStatus::kOk;
          out.x = f.x[k];
          out.y = f.y[k];
          out.theta = f.theta[k];
          out.reliability = f.reliability[k];
        } else {
          out = solve(b, zn[k], options);
        }
      }
    }
  }
#else
  (void)lanes;
#endif
  for (; n < z.size(); ++n) fixes[n] = solve(b, z[n], options);
}

}  // namespace setloc::planar::detail
