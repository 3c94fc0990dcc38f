// The singular set of a planar three-beacon fix: the circle through three
// non-collinear beacons, or the line of three collinear ones (Esteves, Carvalho
// & Couto 2006, §III; docs/planar.md). No bearings give a unique fix there.
#pragma once

#include <cmath>

#include "setloc/planar/fix.hpp"

namespace setloc::sim {

class SingularSet {
 public:
  // The beacons are sorted first so that relabelling them gives the same distances.
  // Collinear when |2 a x b| <= 1e-12 max(|a|^2, |b|^2), with a and b the vectors from
  // the first beacon (in x, then y order) to the other two.
  explicit SingularSet(planar::Beacons beacons);

  // The Euclidean distance of (x, y) to the circle or the line.
  double distance(double x, double y) const {
    if (line_) return std::fabs((x - ox_) * nx_ + (y - oy_) * ny_);
    const double dx = x - ox_, dy = y - oy_;
    return std::fabs(std::sqrt(dx * dx + dy * dy) - radius_);
  }

  bool is_line() const { return line_; }
  // The circle's centre and radius (is_line() false).
  planar::Point2 centre() const { return {ox_, oy_}; }
  double radius() const { return radius_; }

 private:
  bool line_ = false;
  double ox_ = 0, oy_ = 0;  // the circle's centre, or a beacon on the line
  double nx_ = 0, ny_ = 0;  // the line's unit normal
  double radius_ = 0;
};

}  // namespace setloc::sim
