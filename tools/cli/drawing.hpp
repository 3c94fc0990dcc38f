// The figures are drawn by a module, libsetloc_figures.so, loaded the first time a command
// draws: a command that draws nothing does not load Cairo and the two dozen libraries it
// brings, which took more time at process start than a whole localization
// (docs/benchmarks.md). The module is looked for in $SETLOC_FIGURES_MODULE (a file), next to
// the executable (the build tree) and in the install tree (LIBDIR/setloc, relative to the
// executable's bin/), in that order; never in the build tree from an installed command.
#pragma once

#include <string>
#include <vector>

#include "cli/figure.hpp"
#include "cli/map_figure.hpp"
#include "setloc/locate/locate.hpp"

namespace setloc::cli {

// The table the module exports as "setloc_figures_v1".
struct DrawingModule {
  int version = 1;
  void (*write_map)(const MapFigure&, const std::string&, FigureFormat, const PngOptions&, int);
  void (*write_locate_picture)(const std::string&, FigureFormat, const Scene&, const LocateResult&);
  void (*write_bar_chart)(const std::vector<int>&, const std::string&, const std::string&,
                          const std::string&);
  void (*write_scatter)(const std::vector<double>&, const std::vector<double>&, const std::string&,
                        const std::string&, const std::string&, const std::string&);
};

// The loaded module; throws std::runtime_error naming the places looked in when it is missing.
const DrawingModule& drawing_module();

}  // namespace setloc::cli
