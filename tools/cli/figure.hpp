// Figures drawn with Cairo: a page of width x height units (pixels in a PNG,
// points in an SVG or a PDF) with plots (axes, ticks with numeric labels, axis
// titles), colour bars, legends, text in DejaVu Sans and anti-aliased shapes,
// written as PNG, SVG or PDF (format_of reads the file name's ending).
// Page coordinates have y downwards; a Plot maps data (u, v) with v upwards.
// Cairo's types stay in figure.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace setloc::cli {

struct Colour {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;  // each in [0, 1]
  static constexpr Colour rgb8(int r, int g, int b) { return {r / 255.0, g / 255.0, b / 255.0}; }
  constexpr Colour alpha(double opacity) const { return {r, g, b, opacity}; }
};

inline constexpr Colour kBlack{0.0, 0.0, 0.0};
inline constexpr Colour kWhite{1.0, 1.0, 1.0};
inline constexpr Colour kNone{0.0, 0.0, 0.0, 0.0};

// A qualitative palette of twelve colours (candidates, series), cycling.
Colour palette(std::size_t i);

enum class Anchor { kStart, kMiddle, kEnd };  // of text against its point, along the text
enum class Baseline { kAlphabetic, kCentral, kHanging };  // across the text

struct TextStyle {
  double size = 12.0;
  Colour colour = kBlack;
  Anchor anchor = Anchor::kStart;
  Baseline baseline = Baseline::kAlphabetic;
  bool bold = false;
  bool vertical = false;  // read bottom to top
  Colour halo = kNone;    // an outline behind the glyphs, to read over drawing
};

struct Stroke {
  Colour colour = kBlack;
  double width = 1.0;
  bool dashed = false;
};

struct Rect {
  double x = 0.0, y = 0.0, w = 0.0, h = 0.0;  // top-left corner, page units
};

struct Tick {
  double value = 0.0;
  std::string label = {};
};

struct Axis {
  double lo = 0.0, hi = 1.0;
  std::string title = {};
  bool log = false;              // log10 scale, lo > 0
  std::vector<Tick> ticks = {};  // empty: nice_ticks (powers of ten on a log axis)
};

// A raster of 8-bit RGB pixels, row 0 at the top.
struct Raster {
  int width = 0, height = 0;
  std::vector<std::uint32_t> rgb;  // 0xRRGGBB, row by row
  Raster(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h, 0xFFFFFF) {}
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    rgb[static_cast<std::size_t>(y) * width + x] = (std::uint32_t{r} << 16) | (g << 8) | b;
  }
};

// How a legend entry is drawn: a filled box with its outline, an outline only,
// a line, a filled square marker, an arrow, a hollow square marker.
enum class Swatch { kBox, kFrame, kLine, kSquare, kArrow, kHollowSquare };

struct LegendEntry {
  Swatch swatch = Swatch::kBox;
  Colour colour = kBlack;
  std::string label;
};

enum class FigureFormat { kPng, kSvg, kPdf };

// The format a file name's ending names (.png, .svg, .pdf, any case), else `otherwise`.
FigureFormat format_of(const std::string& path, FigureFormat otherwise);

struct PngOptions {
  bool grey = false;    // store as 8-bit grey (the mean of r, g, b)
  int compression = 6;  // zlib level 0-9
};

class Figure;

// A plot area: data (u, v) within the axes' ranges to page coordinates.
// Drawing through a Plot is clipped to its area.
class Plot {
 public:
  double X(double u) const;
  double Y(double v) const;
  const Rect& area() const { return area_; }
  const Axis& x_axis() const { return x_; }
  const Axis& y_axis() const { return y_; }

  void polyline(const std::vector<std::array<double, 2>>& uv, const Stroke& s) const;
  void box(double u0, double u1, double v0, double v1, Colour fill, const Stroke& s) const;
  void disc(double u, double v, double radius, Colour fill, const Stroke& s) const;
  void square(double u, double v, double half_side, Colour fill, const Stroke& s) const;
  void arrow(double u0, double v0, double u1, double v1, const Stroke& s, double head) const;
  // Text at (u, v) shifted by (dx, dy) page units.
  void text(double u, double v, double dx, double dy, const std::string& text,
            const TextStyle& style) const;
  // The raster over [u0, u1] x [v0, v1], one cell a pixel, no smoothing.
  void raster(const Raster& image, double u0, double u1, double v0, double v1) const;
  void frame() const;  // the area's outline, again over what was drawn

 private:
  friend class Figure;
  Plot(Figure* f, Rect area, Axis x, Axis y)
      : figure_(f), area_(area), x_(std::move(x)), y_(std::move(y)) {}
  double fraction(const Axis& a, double value) const;
  Figure* figure_;
  Rect area_;
  Axis x_, y_;
};

class Figure {
 public:
  Figure(double width, double height, Colour background = kWhite);
  ~Figure();
  Figure(const Figure&) = delete;
  Figure& operator=(const Figure&) = delete;

  double width() const { return width_; }
  double height() const { return height_; }

  void text(double x, double y, const std::string& text, const TextStyle& style);
  double text_width(const std::string& text, double size, bool bold = false);
  void line(double x0, double y0, double x1, double y1, const Stroke& s);
  void polyline(const std::vector<std::array<double, 2>>& xy, const Stroke& s);
  void rect(const Rect& r, Colour fill, const Stroke& s);
  void disc(double x, double y, double radius, Colour fill, const Stroke& s);
  // A line from (x0, y0) with a filled head of `head` page units at (x1, y1).
  void arrow(double x0, double y0, double x1, double y1, const Stroke& s, double head);
  void raster(const Raster& image, const Rect& where);

  // A title over the page's top edge (bold, centred on `centre_x`).
  void title(const std::string& text, double centre_x, double y, double size = 15.0);
  // Axes on `area`: frame, ticks outside with labels, axis titles under and left.
  Plot plot(const Rect& area, Axis x, Axis y, double label_size = 11.0);
  // A vertical colour bar: colour(t) for t in [0, 1] from the bottom up, ticks
  // (value = t) with labels on the right, a title above it.
  void colour_bar(const Rect& bar, const std::function<Colour(double)>& colour,
                  const std::vector<Tick>& ticks, const std::string& title,
                  double label_size = 11.0);
  // A framed legend with its top-left corner at (x, y); returns its height.
  double legend(double x, double y, const std::vector<LegendEntry>& entries, double size = 11.0);
  double legend_width(const std::vector<LegendEntry>& entries, double size = 11.0);

  // Throws InvalidInput naming the path when it cannot be written.
  void write(const std::string& path, FigureFormat format, const PngOptions& png = {}) const;

 private:
  friend class Plot;
  struct State;
  std::unique_ptr<State> state_;
  double width_, height_;
};

// "Nice" values covering [lo, hi]: steps of 1, 2 or 5 times a power of ten,
// about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

// A short label for a number: %.3g, exponents without plus sign or leading zero.
std::string short_number(double v);

// Labels for evenly spaced ticks: short_number's, unless two neighbours would read alike
// (117.8, 118, 118.2 at three digits); then every label with the decimals the step needs.
std::vector<std::string> tick_labels(const std::vector<double>& values);

}  // namespace setloc::cli
