// Reading back the figures the command writes: PNG pixels through libpng, the
// page size and glyphs of an SVG written by Cairo. For structural tests: the
// size, that text was drawn, that the data region holds what it should.
#pragma once

#include <png.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

namespace setloc::testing {

struct Pixels {
  int width = 0, height = 0;
  int channels = 0;               // as stored in the file: 1 grey, 3 RGB
  std::vector<std::uint8_t> rgb;  // 3 a pixel, row 0 at the top

  std::array<int, 3> at(int x, int y) const {
    const std::size_t i = 3 * (static_cast<std::size_t>(y) * width + x);
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
  // Pixels in [x0, x1) x [y0, y1) for which `keep` holds.
  template <class Keep>
  int count(int x0, int y0, int x1, int y1, Keep keep) const {
    int n = 0;
    for (int y = std::max(y0, 0); y < std::min(y1, height); ++y) {
      for (int x = std::max(x0, 0); x < std::min(x1, width); ++x) n += keep(at(x, y)) ? 1 : 0;
    }
    return n;
  }
};

inline std::optional<Pixels> read_png(const std::string& path, std::string* error) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    *error = png.message;
    return std::nullopt;
  }
  Pixels p;
  p.width = static_cast<int>(png.width);
  p.height = static_cast<int>(png.height);
  p.channels = (png.format & PNG_FORMAT_FLAG_COLOR) ? 3 : 1;
  png.format = PNG_FORMAT_RGB;
  p.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, p.rgb.data(), 0, nullptr)) {
    *error = png.message;
    png_image_free(&png);
    return std::nullopt;
  }
  return p;
}

// A pixel within `tolerance` of a colour on every channel.
inline auto near_colour(int r, int g, int b, int tolerance = 12) {
  return [=](const std::array<int, 3>& p) {
    return std::abs(p[0] - r) <= tolerance && std::abs(p[1] - g) <= tolerance &&
           std::abs(p[2] - b) <= tolerance;
  };
}
inline bool dark(const std::array<int, 3>& p) { return p[0] < 90 && p[1] < 90 && p[2] < 90; }
inline bool not_white(const std::array<int, 3>& p) {
  return p[0] < 245 || p[1] < 245 || p[2] < 245;
}

struct SvgPage {
  double width = 0, height = 0;  // the width and height attributes, in points
  std::string view_box;
  int glyphs_used = 0;    // <use xlink:href="#glyph..."/>: Cairo draws text as glyph symbols
  int glyph_symbols = 0;  // <symbol id="glyph...">
};

// The value of attribute `name` in the first tag that starts with `open`.
inline std::optional<std::string> attribute(const std::string& text, const std::string& open,
                                            const std::string& name) {
  const std::size_t tag = text.find(open);
  if (tag == std::string::npos) return std::nullopt;
  const std::size_t end = text.find('>', tag);
  const std::size_t at = text.find(" " + name + "=\"", tag);
  if (at == std::string::npos || at > end) return std::nullopt;
  const std::size_t from = at + name.size() + 3;
  return text.substr(from, text.find('"', from) - from);
}

inline std::optional<SvgPage> read_svg_page(const std::string& text) {
  const auto width = attribute(text, "<svg", "width"), height = attribute(text, "<svg", "height"),
             view_box = attribute(text, "<svg", "viewBox");
  if (!width || !height || !view_box) return std::nullopt;
  if (width->find("pt") == std::string::npos || height->find("pt") == std::string::npos) {
    return std::nullopt;
  }
  SvgPage page;
  page.width = std::stod(*width);
  page.height = std::stod(*height);
  page.view_box = *view_box;
  for (std::size_t at = 0; (at = text.find("xlink:href=\"#glyph", at)) != std::string::npos; ++at) {
    ++page.glyphs_used;
  }
  for (std::size_t at = 0;
       (at = text.find("<symbol overflow=\"visible\" id=\"glyph", at)) != std::string::npos; ++at) {
    ++page.glyph_symbols;
  }
  return page;
}

}  // namespace setloc::testing
