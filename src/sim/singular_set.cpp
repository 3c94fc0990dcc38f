#include "setloc/sim/singular_set.hpp"

#include <algorithm>

namespace setloc::sim {

SingularSet::SingularSet(planar::Beacons b) {
  std::sort(b.begin(), b.end(), [](const planar::Point2& p, const planar::Point2& q) {
    return p.x < q.x || (p.x == q.x && p.y < q.y);
  });
  const double ax = b[1].x - b[0].x, ay = b[1].y - b[0].y;
  const double bx = b[2].x - b[0].x, by = b[2].y - b[0].y;
  const double d = 2.0 * (ax * by - ay * bx);
  const double scale2 = std::max(ax * ax + ay * ay, bx * bx + by * by);
  line_ = std::fabs(d) <= 1e-12 * scale2;
  if (line_) {
    const double far_x = ax * ax + ay * ay >= bx * bx + by * by ? ax : bx;
    const double far_y = ax * ax + ay * ay >= bx * bx + by * by ? ay : by;
    const double len = std::hypot(far_x, far_y);
    ox_ = b[0].x;
    oy_ = b[0].y;
    nx_ = -far_y / len;
    ny_ = far_x / len;
  } else {
    const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by;
    ox_ = b[0].x + (by * a2 - ay * b2) / d;
    oy_ = b[0].y + (ax * b2 - bx * a2) / d;
    radius_ = std::hypot(ox_ - b[0].x, oy_ - b[0].y);
  }
}

}  // namespace setloc::sim
