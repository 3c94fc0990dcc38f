// Uniqueness certificate for a candidate (parametric Krawczyk test): with
// F(r, a) = g(r) - a (Bouvet & Garcia 2001, eq. 7), m = mid [x], Y ~ J(m)^-1,
//   K = m - Y F(m, [a]) + (I - Y J([x])) ([x] - m).
// K inside the interior of [x] proves that for every a in [a] the box [x] holds
// exactly one r with g(r) = a (Krawczyk 1969; Neumaier 1990, Thm 5.1.8).
#pragma once

#include "setloc/interval.hpp"
#include "setloc/interval_matrix.hpp"
#include "setloc/locate/distance_box.hpp"

namespace setloc {

enum class Uniqueness {
  kProven,      // exactly one solution in the box for every admissible a
  kNoSolution,  // K and [x] are disjoint: no solution for any admissible a
  kUnproven,    // the test could not decide (box too wide, Jacobian near singular)
  kNotChecked,  // not run (stops between the first and the last reported)
};

const char* to_string(Uniqueness u);

// [x]: box of (r1, r2, r3); a and d2 per beacon pair (kBeaconPairs).
Uniqueness krawczyk_distances(const DistanceBox& x, const IVector3& a, const IVector3& d2);

}  // namespace setloc
