// The simulation study of Esteves, Carvalho & Couto 2006, Section IV: for each
// of five beacon configurations, a robot at every point (i step, j step) of the
// square [0, side]^2 with a random heading measures the three bearings with a
// goniometer (goniometer.hpp) and solves the fix; the position error
// |p_computed - p| and the orientation error |theta_computed - theta| are
// mapped, with each point's zone relative to the singular set (singular_set.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "setloc/planar/fix.hpp"
#include "setloc/sim/zone_statistics.hpp"

namespace setloc::sim {

struct StudyConfiguration {
  const char* name;         // a file name stem
  const char* description;  // in words
  planar::Beacons beacons;
};

// Inside the 100 x 100 square; the collinear ones on y = 20 + 0.75 (x - 10).
inline constexpr std::array<StudyConfiguration, 5> kStudyConfigurations = {{
    {"noncollinear-ccw", "non-collinear, counterclockwise", {{{20, 20}, {80, 30}, {50, 80}}}},
    {"noncollinear-cw", "non-collinear, clockwise", {{{20, 20}, {50, 80}, {80, 30}}}},
    {"collinear-1-middle", "collinear, beacon 1 between 2 and 3", {{{50, 50}, {10, 20}, {90, 80}}}},
    {"collinear-3-middle", "collinear, beacon 3 between 1 and 2", {{{10, 20}, {90, 80}, {50, 50}}}},
    {"collinear-2-middle", "collinear, beacon 2 between 1 and 3", {{{10, 20}, {50, 50}, {90, 80}}}},
}};
inline constexpr std::size_t kStudyConfigurationCount = kStudyConfigurations.size();

struct Simulate2dOptions {
  double step = 0.1;            // grid spacing; points per side floor(side / step) + 1
  double side = 100.0;          // the square [0, side]^2
  double resolution_deg = 1.0;  // goniometer resolution; 0: exact bearings
  std::uint64_t seed = 1;
  planar::Method method = planar::Method::kGgt;
};

// floor(side / step) + 1, the step's rounding forgiven (side 100, step 0.1: 1001).
int points_per_side(const Simulate2dOptions& o);

// The heading of point `index`, uniform in (-pi, pi]: a hash of (seed, index), so that it
// depends on neither the thread count nor the configuration.
double heading_of(std::uint64_t seed, std::uint64_t index);

// Errors per point, row-major from y = 0 upwards; NaN where there is no fix.
// Stored as float (relative precision 6e-8, far below the rounding errors of
// any goniometer) to halve the memory of the maps.
struct ErrorMaps {
  int n = 0;  // points per side
  std::vector<float> position;
  std::vector<float> orientation_deg;
  std::vector<std::uint8_t> zone;  // Zone of each point
};

// All five configurations in one pass over the points, on the threads TBB offers: a point's
// heading and each beacon's measured bearing are drawn once and shared by the configurations
// that place a beacon there, so a configuration's maps are the same as if it were simulated
// alone. Preconditions: step and side positive and finite, resolution_deg >= 0.
std::array<ErrorMaps, kStudyConfigurationCount> simulate2d(const Simulate2dOptions& options);

}  // namespace setloc::sim
