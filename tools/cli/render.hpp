// What the figures module draws (libsetloc_figures, the only code that links Cairo and libpng).
// The command calls these through drawing.hpp, which loads the module on first use; tests may
// link them directly (target setloc_figures_impl).
#pragma once

#include <string>
#include <vector>

#include "cli/figure.hpp"
#include "cli/map_figure.hpp"
#include "setloc/locate/locate.hpp"

namespace setloc::cli {

void render_map(const MapFigure& map, const std::string& path, FigureFormat format,
                const PngOptions& png, int min_map_pixels);
void render_locate_picture(const std::string& path, FigureFormat format, const Scene& scene,
                           const LocateResult& result);
void render_bar_chart(const std::vector<int>& values, const std::string& title,
                      const std::string& xlabel, const std::string& path);
void render_scatter(const std::vector<double>& xs, const std::vector<double>& ys,
                    const std::string& title, const std::string& xlabel, const std::string& ylabel,
                    const std::string& path);

}  // namespace setloc::cli
