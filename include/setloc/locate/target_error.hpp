// Targets off their beacons (the scene's target_error e: centring and pointing of a prism):
// each measured direction is of a point within e of its beacon. Seen from distance r > e the
// direction to the beacon is then within asin(e / r) of the direction to the point (the tangent
// to the ball of radius e; atan(e / r) holds only for an offset across the line of sight), and for
// r <= e it may be any. With r_k >= lo_k on a box, the angle between the directions to beacons i
// and j lies within t_i + t_j of the measured pair's (the triangle inequality on the sphere), so
// [a_ij] = 2 cos([acos(a/2).lo - t, acos(a/2).hi + t] within [0, pi]) holds every distance of the
// box.
#pragma once

#include <array>

#include "setloc/interval.hpp"
#include "setloc/locate/distance_set.hpp"

namespace setloc {

// An upper bound on the angle between the directions to a beacon and to a point within e of it,
// seen from any distance of [r] (pi when r.lo <= e).
double target_angle(double target_error, const Interval& r);

// 2 cos of an angle within t of one whose 2 cos lies in [a].
Interval widen_two_cos(const Interval& a, double t);

// [a] of the three beacon pairs (kBeaconPairs), widened for the distances of the box r.
IVector3 target_widened(const IVector3& a, const DistanceBox& r, double target_error);

// The distance set with target_error: each box is decided against the distance set of [a]
// widened for its own bounds (every distance of the box consistent with the data is in it); a
// box is inside only when it is also inside the set of the unwidened [a], a subset of the true one.
class TargetDistanceSet {
 public:
  TargetDistanceSet(const IVector3& a, const IVector3& d2, double target_error);

  sivia::Verdict test(const DistanceBox& r) const;
  void contract(DistanceBox& r) const;
  sivia::Verdict separate(DistanceBox& r) const;

  DistanceSet widened_for(const DistanceBox& r) const;
  const DistanceSet& unwidened() const { return unwidened_; }

 private:
  IVector3 a_, d2_;
  double target_error_;
  DistanceSet unwidened_;
};

// The paper's natural inclusion function (NaturalDistanceTest) on the widened sets, for bisect.
class TargetNaturalTest {
 public:
  explicit TargetNaturalTest(const TargetDistanceSet& set) : set_(&set) {}
  sivia::Verdict test(const DistanceBox& r) const;

 private:
  const TargetDistanceSet* set_;
};

}  // namespace setloc
