#include "cli/map_figure.hpp"

#include <algorithm>
#include <cmath>

#include "cli/render.hpp"

namespace setloc::cli {

void render_map(const MapFigure& map, const std::string& path, FigureFormat format,
                const PngOptions& png, int min_map_pixels) {
  const int long_side = std::max({map.raster.width, map.raster.height, 1});
  const int factor = std::max(1, (min_map_pixels + long_side - 1) / long_side);
  const double map_w = map.raster.width * factor, map_h = map.raster.height * factor;
  constexpr double kLeft = 78.0, kTop = 58.0, kBarGap = 28.0, kBarWidth = 22.0, kBarLabels = 76.0;
  constexpr double kNoteLine = 17.0;
  const double bottom = 62.0 + kNoteLine * map.notes.size() + 8.0;

  // The page is measured first: a title wider than the map widens it.
  Figure probe(1.0, 1.0);
  const double title_w = probe.text_width(map.title, 15.0, true);
  const double width = std::max(kLeft + map_w + kBarGap + kBarWidth + kBarLabels, title_w + 40.0);
  Figure f(std::ceil(width), std::ceil(kTop + map_h + bottom));
  f.title(map.title, 0.5 * f.width(), 14.0);

  const Plot p = f.plot({kLeft, kTop, map_w, map_h}, {map.x0, map.x1, map.x_title},
                        {map.y0, map.y1, map.y_title});
  p.raster(map.raster, map.x0, map.x1, map.y0, map.y1);
  p.frame();
  const TextStyle label{12.0, kBlack, Anchor::kStart, Baseline::kCentral, true};
  for (const MapMarker& m : map.markers) {
    p.disc(m.x, m.y, 6.5, kWhite, {kBlack, 1.5});
    p.disc(m.x, m.y, 2.0, kBlack, {kNone, 0.0});
    if (m.label.empty()) continue;
    const double w = f.text_width(m.label, label.size, true);
    f.rect({p.X(m.x) + 9.0, p.Y(m.y) - 24.0, w + 8.0, 18.0}, kWhite, {kBlack, 1.0});
    p.text(m.x, m.y, 13.0, -15.0, m.label, label);
  }
  f.colour_bar({kLeft + map_w + kBarGap, kTop, kBarWidth, map_h}, map.bar.colour, map.bar.ticks,
               map.bar.title);
  double y = kTop + map_h + 58.0;
  for (const std::string& note : map.notes) {
    f.text(kLeft, y, note, {11.0, Colour::rgb8(40, 40, 40)});
    y += kNoteLine;
  }
  f.write(path, format, png);
}

}  // namespace setloc::cli
