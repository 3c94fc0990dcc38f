#include "cli/figure.hpp"

#include <cairo.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <new>
#include <numbers>

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include "cli/exit_codes.hpp"

namespace setloc::cli {

struct Figure::State {
  cairo_surface_t* recording = nullptr;
  cairo_t* cr = nullptr;
  // Rasters painted so far: the recording refers to them until it is replayed.
  std::vector<cairo_surface_t*> rasters;
};

namespace {

constexpr const char* kFontFamily = "DejaVu Sans";
constexpr double kTickLength = 5.0;

void set_colour(cairo_t* cr, Colour c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void apply(cairo_t* cr, const Stroke& s) {
  set_colour(cr, s.colour);
  cairo_set_line_width(cr, s.width);
  const double dash[] = {4.0 * s.width, 3.0 * s.width};
  cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
}

// Fills and strokes the current path; either may be transparent.
void fill_and_stroke(cairo_t* cr, Colour fill, const Stroke& s) {
  if (fill.a > 0.0) {
    set_colour(cr, fill);
    cairo_fill_preserve(cr);
  }
  if (s.colour.a > 0.0 && s.width > 0.0) {
    apply(cr, s);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

void select_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

// libpng reports errors by longjmp; the message is kept for the exception.
struct PngError {
  std::jmp_buf jump;
  char message[256] = {};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* e = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", message);
  std::longjmp(e->jump, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Everything with a destructor lives in the caller: longjmp skips none.
bool write_png_rows(std::FILE* f, int width, int height, bool grey, int level,
                    const std::vector<png_bytep>& rows, PngError* error) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, error, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(error->message, sizeof error->message, "out of memory");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (setjmp(error->jump)) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  if (!info) png_error(png, "out of memory");
  png_init_io(png, f);
  png_set_compression_level(png, level);
  // Run-length matches and one filter: fast, and small on maps (flat areas, pixel noise).
  png_set_compression_strategy(png, Z_RLE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               grey ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

constexpr int kMaxImageSide = 32767;  // pixman's, cairo's image backend's

// An image surface of width x height pixels, or why none could be made: cairo's pixels are at
// most 32767 a side (a picture of 85 stops and more is taller), and memory may run out.
cairo_surface_t* image_surface(int width, int height, const std::string& what) {
  cairo_surface_t* image = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height);
  const cairo_status_t status = cairo_surface_status(image);
  if (status == CAIRO_STATUS_SUCCESS) return image;
  cairo_surface_destroy(image);
  if (status == CAIRO_STATUS_NO_MEMORY) throw std::bad_alloc();
  if (width > kMaxImageSide || height > kMaxImageSide) {
    throw InvalidInput(what + ": " + std::to_string(width) + " x " + std::to_string(height) +
                       " pixels, more than the " + std::to_string(kMaxImageSide) +
                       " a side a raster image may have; write it as .svg or .pdf");
  }
  throw InvalidInput(what + ": " + cairo_status_to_string(status));
}

void write_png(cairo_surface_t* recording, int width, int height, const std::string& path,
               const PngOptions& o) {
  cairo_surface_t* image = image_surface(width, height, path + ": cannot write the PNG");
  cairo_t* cr = cairo_create(image);
  cairo_set_source_surface(cr, recording, 0.0, 0.0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  const int stride = cairo_image_surface_get_stride(image);
  const int channels = o.grey ? 1 : 3;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * height * channels);
  std::vector<png_bytep> rows(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    const auto* src =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    std::uint8_t* dst = pixels.data() + static_cast<std::size_t>(y) * width * channels;
    rows[static_cast<std::size_t>(y)] = dst;
    for (int x = 0; x < width; ++x) {
      const std::uint32_t p = src[x];
      const std::uint8_t r = (p >> 16) & 0xFF, g = (p >> 8) & 0xFF, b = p & 0xFF;
      if (o.grey) {
        dst[x] = static_cast<std::uint8_t>((r + g + b + 1) / 3);
      } else {
        dst[3 * x] = r, dst[3 * x + 1] = g, dst[3 * x + 2] = b;
      }
    }
  }
  cairo_surface_destroy(image);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw InvalidInput(path + ": cannot write: " + std::strerror(errno));
  PngError error;
  errno = 0;
  const bool ok = write_png_rows(f, width, height, o.grey, o.compression, rows, &error);
  const int write_errno = errno;  // libpng's "Write Error" names no cause; fwrite's errno does
  const bool closed = std::fclose(f) == 0;
  if (!ok && write_errno != 0)
    throw InvalidInput(path + ": cannot write: " + std::strerror(write_errno));
  if (!ok) throw InvalidInput(path + ": cannot write the PNG: " + error.message);
  if (!closed) throw InvalidInput(path + ": cannot write: " + std::strerror(errno));
}

}  // namespace

// ---- Plot

double Plot::fraction(const Axis& a, double value) const {
  if (a.log) return (std::log10(value) - std::log10(a.lo)) / (std::log10(a.hi) - std::log10(a.lo));
  return (value - a.lo) / (a.hi - a.lo);
}

double Plot::X(double u) const { return area_.x + fraction(x_, u) * area_.w; }
double Plot::Y(double v) const { return area_.y + area_.h - fraction(y_, v) * area_.h; }

namespace {

// Clips the figure's drawing to a plot's area while alive.
class Clip {
 public:
  Clip(cairo_t* cr, const Rect& r) : cr_(cr) {
    cairo_save(cr);
    cairo_rectangle(cr, r.x, r.y, r.w, r.h);
    cairo_clip(cr);
  }
  ~Clip() { cairo_restore(cr_); }
  Clip(const Clip&) = delete;
  Clip& operator=(const Clip&) = delete;

 private:
  cairo_t* cr_;
};

}  // namespace

void Plot::polyline(const std::vector<std::array<double, 2>>& uv, const Stroke& s) const {
  std::vector<std::array<double, 2>> xy;
  xy.reserve(uv.size());
  for (const auto& p : uv) xy.push_back({X(p[0]), Y(p[1])});
  const Clip clip(figure_->state_->cr, area_);
  figure_->polyline(xy, s);
}

void Plot::box(double u0, double u1, double v0, double v1, Colour fill, const Stroke& s) const {
  const double x0 = X(u0), x1 = X(u1), y0 = Y(v1), y1 = Y(v0);
  const Clip clip(figure_->state_->cr, area_);
  figure_->rect({x0, y0, x1 - x0, y1 - y0}, fill, s);
}

void Plot::disc(double u, double v, double radius, Colour fill, const Stroke& s) const {
  const Clip clip(figure_->state_->cr, area_);
  figure_->disc(X(u), Y(v), radius, fill, s);
}

void Plot::square(double u, double v, double half_side, Colour fill, const Stroke& s) const {
  const Clip clip(figure_->state_->cr, area_);
  figure_->rect({X(u) - half_side, Y(v) - half_side, 2 * half_side, 2 * half_side}, fill, s);
}

void Plot::arrow(double u0, double v0, double u1, double v1, const Stroke& s, double head) const {
  const Clip clip(figure_->state_->cr, area_);
  figure_->arrow(X(u0), Y(v0), X(u1), Y(v1), s, head);
}

void Plot::text(double u, double v, double dx, double dy, const std::string& text,
                const TextStyle& style) const {
  figure_->text(X(u) + dx, Y(v) + dy, text, style);
}

void Plot::raster(const Raster& image, double u0, double u1, double v0, double v1) const {
  const double x0 = X(u0), x1 = X(u1), y0 = Y(v1), y1 = Y(v0);
  const Clip clip(figure_->state_->cr, area_);
  figure_->raster(image, {x0, y0, x1 - x0, y1 - y0});
}

void Plot::frame() const {
  figure_->rect({area_.x - 0.5, area_.y - 0.5, area_.w + 1.0, area_.h + 1.0}, kNone, {});
}

// ---- Figure

Figure::Figure(double width, double height, Colour background)
    : state_(std::make_unique<State>()), width_(width), height_(height) {
  const cairo_rectangle_t extents{0.0, 0.0, width, height};
  state_->recording = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &extents);
  state_->cr = cairo_create(state_->recording);
  cairo_set_line_join(state_->cr, CAIRO_LINE_JOIN_ROUND);
  set_colour(state_->cr, background);
  cairo_paint(state_->cr);
}

Figure::~Figure() {
  cairo_destroy(state_->cr);
  cairo_surface_destroy(state_->recording);
  for (cairo_surface_t* s : state_->rasters) cairo_surface_destroy(s);
}

void Figure::text(double x, double y, const std::string& text, const TextStyle& style) {
  cairo_t* cr = state_->cr;
  select_font(cr, style.size, style.bold);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  double along = 0.0;
  if (style.anchor == Anchor::kMiddle) along = -0.5 * e.x_advance;
  if (style.anchor == Anchor::kEnd) along = -e.x_advance;
  // DejaVu Sans: capitals and digits stand 0.73 em above the baseline.
  double across = 0.0;
  if (style.baseline == Baseline::kCentral) across = 0.365 * style.size;
  if (style.baseline == Baseline::kHanging) across = 0.73 * style.size;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (style.vertical) cairo_rotate(cr, -0.5 * std::numbers::pi);
  cairo_move_to(cr, along, across);
  if (style.halo.a > 0.0) {
    cairo_text_path(cr, text.c_str());
    apply(cr, {style.halo, 3.0});
    cairo_stroke(cr);
    cairo_move_to(cr, along, across);
  }
  set_colour(cr, style.colour);
  cairo_show_text(cr, text.c_str());
  cairo_new_path(cr);
  cairo_restore(cr);
}

double Figure::text_width(const std::string& text, double size, bool bold) {
  select_font(state_->cr, size, bold);
  cairo_text_extents_t e;
  cairo_text_extents(state_->cr, text.c_str(), &e);
  return e.x_advance;
}

void Figure::line(double x0, double y0, double x1, double y1, const Stroke& s) {
  polyline({{x0, y0}, {x1, y1}}, s);
}

void Figure::polyline(const std::vector<std::array<double, 2>>& xy, const Stroke& s) {
  if (xy.size() < 2) return;
  cairo_t* cr = state_->cr;
  cairo_move_to(cr, xy[0][0], xy[0][1]);
  for (std::size_t i = 1; i < xy.size(); ++i) cairo_line_to(cr, xy[i][0], xy[i][1]);
  fill_and_stroke(cr, kNone, s);
}

void Figure::rect(const Rect& r, Colour fill, const Stroke& s) {
  cairo_rectangle(state_->cr, r.x, r.y, r.w, r.h);
  fill_and_stroke(state_->cr, fill, s);
}

void Figure::disc(double x, double y, double radius, Colour fill, const Stroke& s) {
  cairo_new_sub_path(state_->cr);
  cairo_arc(state_->cr, x, y, radius, 0.0, 2.0 * std::numbers::pi);
  fill_and_stroke(state_->cr, fill, s);
}

void Figure::arrow(double x0, double y0, double x1, double y1, const Stroke& s, double head) {
  const double dx = x1 - x0, dy = y1 - y0, length = std::hypot(dx, dy);
  if (!(length > 0.0)) return;
  const double ux = dx / length, uy = dy / length;
  const double bx = x1 - head * ux, by = y1 - head * uy;  // the head's base
  line(x0, y0, bx, by, s);
  cairo_t* cr = state_->cr;
  cairo_move_to(cr, x1, y1);
  cairo_line_to(cr, bx - 0.45 * head * uy, by + 0.45 * head * ux);
  cairo_line_to(cr, bx + 0.45 * head * uy, by - 0.45 * head * ux);
  cairo_close_path(cr);
  fill_and_stroke(cr, s.colour, {s.colour, 0.5 * s.width});
}

void Figure::raster(const Raster& image, const Rect& where) {
  if (image.width <= 0 || image.height <= 0) return;
  cairo_surface_t* surface = image_surface(image.width, image.height, "an image in the figure");
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(data + static_cast<std::ptrdiff_t>(y) * stride,
                image.rgb.data() + static_cast<std::size_t>(y) * image.width,
                static_cast<std::size_t>(image.width) * sizeof(std::uint32_t));
  }
  cairo_surface_mark_dirty(surface);
  state_->rasters.push_back(surface);
  cairo_t* cr = state_->cr;
  cairo_save(cr);
  cairo_translate(cr, where.x, where.y);
  cairo_scale(cr, where.w / image.width, where.h / image.height);
  cairo_set_source_surface(cr, surface, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, 0.0, 0.0, image.width, image.height);
  cairo_fill(cr);
  cairo_restore(cr);
}

void Figure::title(const std::string& text, double centre_x, double y, double size) {
  this->text(centre_x, y, text, {size, kBlack, Anchor::kMiddle, Baseline::kHanging, true, false});
}

Plot Figure::plot(const Rect& area, Axis x, Axis y, double label_size) {
  const auto ticks_of = [](const Axis& a) {
    if (!a.ticks.empty()) return a.ticks;
    std::vector<Tick> ticks;
    if (a.log) {
      for (double e = std::ceil(std::log10(a.lo) - 1e-9); e <= std::log10(a.hi) + 1e-9; e += 1.0) {
        // Plain decimals from 0.0001 to 100000, which read faster than exponents.
        const double v = std::pow(10.0, e);
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        ticks.push_back({v, v >= 1e-4 && v < 1e6 ? std::string(text) : short_number(v)});
      }
    } else {
      const std::vector<double> values = nice_ticks(a.lo, a.hi, 6);
      const std::vector<std::string> labels = tick_labels(values);
      for (std::size_t i = 0; i < values.size(); ++i) ticks.push_back({values[i], labels[i]});
    }
    return ticks;
  };
  const Plot p(this, area, std::move(x), std::move(y));
  const Stroke tick{kBlack, 1.0};
  const TextStyle label{label_size, kBlack, Anchor::kMiddle, Baseline::kHanging};
  for (const Tick& t : ticks_of(p.x_)) {
    const double px = p.X(t.value);
    if (px < area.x - 0.5 || px > area.x + area.w + 0.5) continue;
    line(px, area.y + area.h + 0.5, px, area.y + area.h + 0.5 + kTickLength, tick);
    text(px, area.y + area.h + kTickLength + 3.0, t.label, label);
  }
  double widest = 0.0;
  for (const Tick& t : ticks_of(p.y_)) {
    const double py = p.Y(t.value);
    if (py < area.y - 0.5 || py > area.y + area.h + 0.5) continue;
    line(area.x - 0.5, py, area.x - 0.5 - kTickLength, py, tick);
    text(area.x - kTickLength - 3.0, py, t.label,
         {label_size, kBlack, Anchor::kEnd, Baseline::kCentral});
    widest = std::max(widest, text_width(t.label, label_size));
  }
  const TextStyle axis_title{label_size + 1.0, kBlack, Anchor::kMiddle, Baseline::kAlphabetic};
  if (!p.x_.title.empty()) {
    text(area.x + 0.5 * area.w, area.y + area.h + kTickLength + 3.0 + 2.2 * label_size, p.x_.title,
         axis_title);
  }
  if (!p.y_.title.empty()) {
    TextStyle vertical = axis_title;
    vertical.vertical = true;
    text(area.x - kTickLength - 8.0 - widest, area.y + 0.5 * area.h, p.y_.title, vertical);
  }
  p.frame();
  return p;
}

void Figure::colour_bar(const Rect& bar, const std::function<Colour(double)>& colour,
                        const std::vector<Tick>& ticks, const std::string& title,
                        double label_size) {
  cairo_t* cr = state_->cr;
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0.0, bar.y + bar.h, 0.0, bar.y);
  constexpr int kStops = 64;
  for (int k = 0; k <= kStops; ++k) {
    const double t = static_cast<double>(k) / kStops;
    const Colour c = colour(t);
    cairo_pattern_add_color_stop_rgb(gradient, t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, bar.x, bar.y, bar.w, bar.h);
  cairo_set_source(cr, gradient);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);
  rect({bar.x - 0.5, bar.y - 0.5, bar.w + 1.0, bar.h + 1.0}, kNone, {});
  for (const Tick& t : ticks) {
    const double py = bar.y + bar.h - t.value * bar.h;
    line(bar.x + bar.w + 0.5, py, bar.x + bar.w + 0.5 + kTickLength, py, {});
    text(bar.x + bar.w + kTickLength + 3.0, py, t.label,
         {label_size, kBlack, Anchor::kStart, Baseline::kCentral});
  }
  text(bar.x, bar.y - 8.0, title,
       {label_size + 1.0, kBlack, Anchor::kStart, Baseline::kAlphabetic, true});
}

namespace {
constexpr double kSwatch = 22.0;
}

double Figure::legend_width(const std::vector<LegendEntry>& entries, double size) {
  double widest = 0.0;
  for (const LegendEntry& e : entries) widest = std::max(widest, text_width(e.label, size));
  return widest + kSwatch + 0.5 * size + 16.0;
}

double Figure::legend(double x, double y, const std::vector<LegendEntry>& entries, double size) {
  const double row = 1.6 * size, pad = 8.0;
  const double w = legend_width(entries, size), h = entries.size() * row + 2 * pad - 0.6 * size;
  rect({x, y, w, h}, kWhite.alpha(0.9), {Colour::rgb8(120, 120, 120), 0.8});
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const LegendEntry& e = entries[i];
    const double cy = y + pad + 0.5 * size + i * row, sx = x + pad;
    switch (e.swatch) {
      case Swatch::kBox:
        rect({sx, cy - 0.4 * size, kSwatch, 0.8 * size}, e.colour.alpha(0.35), {e.colour, 1.2});
        break;
      case Swatch::kLine:
        line(sx, cy, sx + kSwatch, cy, {e.colour, 2.0});
        break;
      case Swatch::kFrame:
        rect({sx, cy - 0.4 * size, kSwatch, 0.8 * size}, kNone, {e.colour, 1.6});
        break;
      case Swatch::kSquare:
        rect({sx + 0.5 * kSwatch - 0.4 * size, cy - 0.4 * size, 0.8 * size, 0.8 * size}, e.colour,
             {kNone, 0.0});
        break;
      case Swatch::kArrow:
        arrow(sx, cy, sx + kSwatch, cy, {e.colour, 2.0}, 0.6 * size);
        break;
      case Swatch::kHollowSquare:
        rect({sx + 0.5 * kSwatch - 0.35 * size, cy - 0.35 * size, 0.7 * size, 0.7 * size}, kWhite,
             {e.colour, 1.4});
        break;
    }
    text(sx + kSwatch + 0.5 * size, cy, e.label,
         {size, kBlack, Anchor::kStart, Baseline::kCentral});
  }
  return h;
}

void Figure::write(const std::string& path, FigureFormat format, const PngOptions& png) const {
  cairo_surface_flush(state_->recording);
  if (format == FigureFormat::kPng) {
    write_png(state_->recording, static_cast<int>(std::ceil(width_)),
              static_cast<int>(std::ceil(height_)), path, png);
    return;
  }
  // One stream of our own, so that a file that cannot be made or written is named with the
  // system's reason (cairo's own says "error while writing to output stream").
  std::FILE* const f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw InvalidInput(path + ": cannot write: " + std::strerror(errno));
  struct Stream {
    std::FILE* file;
    int error = 0;  // errno of the first failed write
  } stream{f};
  const cairo_write_func_t put = [](void* closure, const unsigned char* data, unsigned int n) {
    auto* s = static_cast<Stream*>(closure);
    errno = 0;
    if (s->error == 0 && std::fwrite(data, 1, n, s->file) != n) s->error = errno != 0 ? errno : EIO;
    return s->error == 0 ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
  };
  cairo_surface_t* out = format == FigureFormat::kSvg
                             ? cairo_svg_surface_create_for_stream(put, &stream, width_, height_)
                             : cairo_pdf_surface_create_for_stream(put, &stream, width_, height_);
  cairo_t* cr = cairo_create(out);
  cairo_set_source_surface(cr, state_->recording, 0.0, 0.0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_finish(out);
  const cairo_status_t status = cairo_surface_status(out);
  cairo_surface_destroy(out);
  errno = 0;
  if (stream.error == 0 && (std::fflush(f) != 0 || std::ferror(f) != 0))
    stream.error = errno != 0 ? errno : EIO;
  errno = 0;
  if (std::fclose(f) != 0 && stream.error == 0) stream.error = errno != 0 ? errno : EIO;
  if (stream.error != 0)
    throw InvalidInput(path + ": cannot write: " + std::strerror(stream.error));
  if (status != CAIRO_STATUS_SUCCESS) {
    throw InvalidInput(path + ": cannot write: " + cairo_status_to_string(status));
  }
}

}  // namespace setloc::cli
