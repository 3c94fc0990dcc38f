// The set inversion problem of one association at one stop, as sivia sees it
// (private to the engine): the three distance equations over boxes of
// (r1, r2, r3), their contractor (exact projections to a fixpoint), the exact
// inclusion test, and the paper's natural inclusion function for "bisect".
#pragma once

#include <array>
#include <vector>

#include "setloc/locate/distance_constraint.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"
#include "sivia/box.hpp"
#include "sivia/inclusion_test.hpp"

namespace setloc::locate_detail {

using Box3 = sivia::Box<3>;

struct DistanceSystem {
  std::array<DistanceConstraint, 3> c;  // beacon pairs kBeaconPairs
};

DistanceSystem distance_system(const std::array<Interval, 3>& a, const std::array<Interval, 3>& d2);

// Exact projections of the three equations on both of their variables, in
// turn, until no width shrinks by more than 10% (at most 8 rounds).
class DistanceContractor {
 public:
  explicit DistanceContractor(const DistanceSystem& s) : s_(s) {}
  void contract(Box3& x) const;

 private:
  DistanceSystem s_;
};

// Inside when every g_p([x]) (exact range) lies in [a_p]; outside when one misses.
class DistanceTest {
 public:
  explicit DistanceTest(const DistanceSystem& s) : s_(s) {}
  sivia::Verdict test(const Box3& x) const;

 private:
  DistanceSystem s_;
};

// Bouvet & Garcia 2001, eq. 4 with every operator replaced by its interval extension:
// [g] = [ri]/[rj] + [rj]/[ri] - [d2]/([ri][rj]).
class NaturalDistanceTest {
 public:
  explicit NaturalDistanceTest(const DistanceSystem& s) : s_(s) {}
  sivia::Verdict test(const Box3& x) const;

 private:
  DistanceSystem s_;
};

// r lies in the union of predicted boxes: [x] becomes the hull of its
// intersections with them (empty when it meets none).
class UnionOfBoxesContractor {
 public:
  explicit UnionOfBoxesContractor(const std::vector<Box3>* boxes) : boxes_(boxes) {}
  void contract(Box3& x) const;

 private:
  const std::vector<Box3>* boxes_;
};

// Membership of the union of predicted boxes: inside when [x] lies in one of
// them, outside when it meets none.
class UnionOfBoxesTest {
 public:
  explicit UnionOfBoxesTest(const std::vector<Box3>* boxes) : boxes_(boxes) {}
  sivia::Verdict test(const Box3& x) const;

 private:
  const std::vector<Box3>* boxes_;
};

// The search box of stop 0, [range_min, range_max]^3 as decimals (outward).
Box3 range_box(const Scene& scene);

// The travelled distance within its bound, both read as decimals (outward).
Interval odometry_interval(double odometry, double odometry_error);

// Prediction (eq. 13): every r' = |B_k - C'| for a sensor C' reached from a
// sensor C with distances r in [r] by a straight move delta in [delta] along
// its xS axis plus a drift of length <= alpha.hi: with c_k = cos(l) cos(s) of
// beacon k's direction at C, r' = sqrt(r^2 + delta^2 - 2 c_k delta r) + alpha,
// written as sqrt((r - delta c_k)^2 + delta^2 (1 - c_k^2)) so that r appears
// once, and kept in [0, +inf): a distance may reach 0 (the sensor next to a
// beacon). Domain: [r] in [0, +inf], [c] in [-1, 1], any [delta] (a negative
// delta is a move backwards).
Box3 predict(const Box3& r, const std::array<Interval, 3>& c, const Interval& delta,
             const Interval& alpha);

}  // namespace setloc::locate_detail
