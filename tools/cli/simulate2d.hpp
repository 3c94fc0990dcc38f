// `setloc simulate2d`: the simulation study of Esteves, Carvalho & Couto 2006, Section IV
// (docs/cli.md), whose models are setloc/sim/simulate2d.hpp: the options, the error maps
// drawn grey (darker = larger) and their statistics as a CSV.
#pragma once

#include <string>

#include "setloc/sim/simulate2d.hpp"

namespace CLI {
class App;
}

namespace setloc::cli {

struct Simulate2dOptions {
  std::string out_dir;
  sim::Simulate2dOptions model;   // grid, goniometer resolution, seed, method
  double clip_percentile = 99.0;  // the colour scale saturates (black) here
  int compression = 2;            // zlib level of the PNGs
  int threads = 0;                // 0: all cores
};

CLI::App* add_simulate2d_command(CLI::App& app, Simulate2dOptions* options);

// Writes the PNGs and DIR/summary.csv, prints the summary on standard output.
// Throws InvalidInput for unusable options or an unwritable DIR.
int run_simulate2d(const Simulate2dOptions& options);

}  // namespace setloc::cli
