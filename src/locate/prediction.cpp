#include "prediction.hpp"

#include <cmath>

namespace setloc::locate_detail {

DistanceBox range_box(const Scene& scene) {
  return DistanceBox::filled(hull(decimal(scene.range_min), decimal(scene.range_max)));
}

Interval odometry_interval(double odometry, double odometry_error) {
  return decimal(odometry) + decimal_bound(odometry_error);
}

DistanceBox predict(const DistanceBox& r, const IVector3& c, const Interval& delta,
                    const Interval& alpha) {
  const Interval non_negative(0.0, detail::kInf);
  DistanceBox out;
  for (int k = 0; k < 3; ++k) {
    // 1 - c^2 >= 0 in exact arithmetic; rounding may leave a negative lower
    // bound, which is dropped. A negative delta (the odometry's bound reaching
    // below 0) is a move backwards, for which the formula holds as well.
    const Interval rr = sqrt(sqr(r[k] - delta * c[k]) +
                             sqr(delta) * intersect(Interval(1.0) - sqr(c[k]), non_negative));
    out[k] = intersect(rr + alpha, non_negative);
  }
  return out;
}

}  // namespace setloc::locate_detail
