// The distances consistent with one association's measurements at one stop: the set that every
// paving of the engine inverts (Bouvet & Garcia 2001, eqs. 4, 5, 9). For each beacon pair (i, j) of
// kBeaconPairs,
//   r_i² + r_j² − a r_i r_j = d² for some a ∈ [a_ij] and d² ∈ [d_ij²], with r in [0, +∞]³.
// For r_i r_j >= 0 the left side decreases in a, so the pair's set is a ring between two ellipses,
// Q(a_hi) <= d²_hi and Q(a_lo) >= d²_lo; in u = r_i + r_j, v = r_i − r_j both are axis-aligned,
// Q(a) = ((2 − a) u² + (2 + a) v²) / 4. The ring form has no division, so it holds at r = 0 too.
//
// Three ways to decide a box, all guaranteed (docs/guarantee.md):
//  - DistanceSet: the ring test and its projection in (u, v), in branch-free outward steps
//    (sivia/fast_interval.hpp) on boxes within (0, 2^250]³, then on the boxes it leaves
//    undecided the exact projection of distance_constraint.hpp; boxes touching 0 or beyond take
//    the exact projection and the test with the core's operators. What the engine's default
//    method (contract) runs.
//  - NaturalDistanceTest: the paper's natural inclusion function of eq. 4, bisection only (the
//    method bisect, the baseline every fast result is checked against).
//  - distance_hc4(): HC4Revise on the polynomial form, a third, independent contractor.
#pragma once

#include <array>

#include "setloc/interval.hpp"
#include "setloc/interval_matrix.hpp"
#include "setloc/locate/distance_box.hpp"
#include "setloc/locate/distance_constraint.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"
#include "sivia/box.hpp"
#include "sivia/hc4.hpp"
#include "sivia/inclusion_test.hpp"

namespace setloc {

class DistanceSet {
 public:
  enum class Projection {
    // The ring decides what it can; every box it leaves undecided also takes the exact
    // projection of each equation, to a fixpoint (distance_constraint.hpp). The engine's.
    kRingThenExact,
    // The ring's projection and test alone: about 4x more boxes, each cheaper, and looser hulls.
    kRing,
  };

  // a: 2 cos(angle between the measured directions) and d2: the squared beacon distance, per
  // beacon pair (kBeaconPairs). [a] is taken within [-2, 2], where every cosine lies.
  DistanceSet(const IVector3& a, const IVector3& d2,
              Projection projection = Projection::kRingThenExact);

  // kInside when every r of the box is in the set, kOutside when none is, else kUnknown.
  sivia::Verdict test(const DistanceBox& r) const;

  // Shrinks r without losing a point of the set (empty when it proves none is left): the ring
  // projections, then (kRingThenExact) the exact ones.
  void contract(DistanceBox& r) const;

  // contract(), then test() on what is left, sharing the work: a pair whose ring holds the whole
  // box is neither projected nor tested again (sivia/separator.hpp). The box left is contract()'s
  // except on a box proven outside, which may be left larger; the verdict is the same.
  sivia::Verdict separate(DistanceBox& r) const;

  const std::array<DistanceConstraint, 3>& constraints() const { return constraints_; }

  // One pair's ring: Q(a) = c1(a) u² + c2(a) v² with its coefficients as bounds (all >= 0).
  struct Ring {
    int i, j;
    double c1h_lo, c1h_hi, c2h_lo, c2h_hi;  // a = a_hi: Q <= d²_hi (inside the outer ellipse)
    double c1l_lo, c1l_hi, c2l_lo, c2l_hi;  // a = a_lo: Q >= d²_lo (outside the inner ellipse)
    double d2_lo, d2_hi;
    // Reciprocal bounds for the projection: inv_c1h >= 1 / c1h, inv_c1l <= 1 / c1l, ...
    double inv_c1h, inv_c2h, inv_c1l, inv_c2l;
    bool ellipses;  // every coefficient > 0: both ellipses are proper
  };

 private:
  // held[p]: pair p's ring holds a box that contains r, so every point of r satisfies the pair
  // and its exact projections would return their input: they are skipped.
  void contract_exact(DistanceBox& r, const std::array<bool, 3>& held = {}) const;

  Projection projection_;
  bool fast_projections_ = false;  // every constraint allows its projection's fast steps
  std::array<DistanceConstraint, 3> constraints_;
  std::array<DistanceProjection, 3> projections_;
  std::array<Ring, 3> rings_;
};

// Bouvet & Garcia 2001, eq. 4 with every operator replaced by its interval extension:
// [g] = [ri]/[rj] + [rj]/[ri] − [d2]/([ri][rj]), inside when each [g] lies in [a], outside when one
// misses it. No contraction: the plain SIVIA of the paper.
class NaturalDistanceTest {
 public:
  explicit NaturalDistanceTest(const DistanceSet& set) : constraints_(set.constraints()) {}
  sivia::Verdict test(const DistanceBox& r) const;

 private:
  std::array<DistanceConstraint, 3> constraints_;
};

// The distance set of association m (beacon k seen as measurement m[k]) at stop `stop` of a
// scene, from the measurement intervals locate() builds (measurement.hpp).
DistanceSet distance_set(
    const Scene& scene, int stop, const Association& m,
    DistanceSet::Projection projection = DistanceSet::Projection::kRingThenExact);

// HC4Revise on the constraints as the paper writes them, r_i² + r_j² − [a] r_i r_j ∈ [d²].
sivia::Hc4<3> distance_hc4(const DistanceSet& set);

}  // namespace setloc
