// Input checks and results the planar solvers share (private, not installed).
#pragma once

#include <cmath>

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

}  // namespace setloc::planar::detail
