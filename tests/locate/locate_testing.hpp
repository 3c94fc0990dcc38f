// Helpers shared by the localization tests.
#pragma once

#include <algorithm>
#include <cstdlib>

#include "setloc/locate/locate.hpp"

namespace setloc::testing {

// Trial counts scale with SETLOC_TEST_SCALE (0.1 in the sanitizer build).
inline int scaled(int n) {
  const char* s = std::getenv("SETLOC_TEST_SCALE");
  const double f = s ? std::atof(s) : 1.0;
  return std::max(1, static_cast<int>(n * (f > 0 ? f : 1.0)));
}

// Whether a candidate of association m holds r.
inline bool covered(const StopResult& stop, const Association& m, const Eigen::Vector3d& r) {
  for (const Candidate& c : stop.candidates)
    if (c.association == m && c.contains(r)) return true;
  return false;
}

// The truth at one stop against its candidates: whether a candidate of the true association
// holds the true distances, and whether one of those also holds the true position in its box.
struct Coverage {
  bool in = false;
  bool enclosed = false;
};
inline Coverage coverage(const StopResult& stop, const Association& m, const Eigen::Vector3d& r,
                         const Eigen::Vector3d& position) {
  Coverage out;
  for (const Candidate& c : stop.candidates) {
    if (c.association != m || !c.contains(r)) continue;
    out.in = true;
    out.enclosed = out.enclosed || contains(c.enclosure.position, position);
  }
  return out;
}

}  // namespace setloc::testing
