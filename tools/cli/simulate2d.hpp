// `setloc simulate2d`: the simulation study of Esteves, Carvalho & Couto 2006, Section IV
// (docs/cli.md). For each of five beacon configurations, a robot at
// every point (i step, j step) of the square [0, side]^2 with a random heading
// measures the three bearings, rounds them to the goniometer resolution and
// solves the fix; the position error |p_computed - p| and the orientation
// error |theta_computed - theta| are mapped (grey, darker = larger) and summarised.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "cli/triangulate.hpp"
#include "setloc/planar/fix.hpp"

namespace CLI {
class App;
}

namespace setloc::cli {

struct StudyConfiguration {
  const char* name;         // file name stem and `config` column
  const char* description;  // for --help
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

struct Simulate2dOptions {
  std::string out_dir;
  double step = 0.1;            // grid spacing; points per side floor(side / step) + 1
  double side = 100.0;          // the square [0, side]^2
  double resolution_deg = 1.0;  // goniometer resolution; 0: exact bearings
  std::uint64_t seed = 1;
  PlanarMethod method = PlanarMethod::kGgt;
  double clip_percentile = 99.0;  // the colour scale saturates (black) here
  int compression = 2;            // zlib level of the PNGs
  int threads = 0;                // 0: all cores
};

CLI::App* add_simulate2d_command(CLI::App& app, Simulate2dOptions* options);

// Writes the PNGs and DIR/summary.csv, prints the summary on standard output.
// Throws InvalidInput for unusable options or an unwritable DIR.
int run_simulate2d(const Simulate2dOptions& options);

}  // namespace setloc::cli
