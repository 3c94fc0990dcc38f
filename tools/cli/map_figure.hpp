// A map figure (the error maps of simulate2d, the GDOP maps): a raster over a
// world region with axes in world units, a title, numbered beacon markers, a
// labelled colour bar and notes under the map.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cli/figure.hpp"

namespace setloc::cli {

struct MapMarker {
  double x = 0.0, y = 0.0;  // world
  std::string label;
};

struct ColourBar {
  std::string title;                     // above the bar, e.g. "error (m)"
  std::function<Colour(double)> colour;  // t in [0, 1], bottom (0) to top (1)
  std::vector<Tick> ticks;               // value = t
};

struct MapFigure {
  std::string title;
  Raster raster{0, 0};
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;  // world edges of the raster's cells
  std::vector<MapMarker> markers;
  ColourBar bar;
  std::vector<std::string> notes;  // lines under the map
  std::string x_title = "x", y_title = "y";
};

// Rasters smaller than min_map_pixels on their long side are enlarged by an
// integer factor so that the labels keep their size against the map. Throws
// InvalidInput naming the path when it cannot be written.
void write_map(const MapFigure& map, const std::string& path, FigureFormat format,
               const PngOptions& png, int min_map_pixels = 480);

}  // namespace setloc::cli
