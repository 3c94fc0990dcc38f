// `setloc gdop`: maps of the geometric dilution of precision of Kelly (2004)
// over a region (docs/cli.md): the closed forms of setloc/gdop.hpp,
// or the standard deviations of C_x = sigma^2 H^-1 H^-T, on a log colour scale.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "setloc/gdop.hpp"

namespace CLI {
class App;
}

namespace setloc::cli {

enum class GdopQuantity {
  kDeterminant,  // |det H^-1| (Kelly's GDOP)
  kPosition,     // sqrt(C_xx + C_yy), length units
  kHeading,      // sqrt(C_thth) in degrees (triangulation only)
};

struct GdopOptions {
  std::vector<planar::Point2> beacons;
  gdop::Model model = gdop::Model::kTriangulation;
  std::string out;
  std::optional<std::array<double, 4>> region;  // x0, y0, x1, y1
  int width = 0, height = 0;  // pixels; 0: 800 on the long side (or from resolution)
  double resolution = 0.0;    // world units per pixel; 0: from the size
  GdopQuantity quantity = GdopQuantity::kDeterminant;  // the contract's map: GDOP, every model
  double sigma_deg = 1.0;                              // bearing standard deviation
  double sigma_range = 1.0;                            // range standard deviation (kRange)
  std::optional<double> scale_min, scale_max;          // default: 1st and 99th percentiles
  int compression = 2;
  int threads = 0;
};

CLI::App* add_gdop_command(CLI::App& app, GdopOptions* options);

// The values at the pale and dark ends of the colour scale, from the options and the map's
// minimum and 1st and 99th percentiles of its finite values: --scale-min and --scale-max, or the
// percentiles; one given alone is kept, and the other end is a decade away when the percentile
// is not beyond it.
std::pair<double, double> colour_scale_ends(const GdopOptions& o, double min, double p1,
                                            double p99);

// Writes the PNG and prints a one-row CSV summary on standard output.
// Throws InvalidInput naming the option for unusable arguments.
int run_gdop(const GdopOptions& options);

}  // namespace setloc::cli
