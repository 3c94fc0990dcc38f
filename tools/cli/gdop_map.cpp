#include "cli/gdop_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <utility>

#include <CLI/CLI.hpp>

#include "cli/choice.hpp"
#include "cli/common.hpp"
#include "cli/exit_codes.hpp"
#include "cli/map_figure.hpp"
#include "sivia/parallel.hpp"

namespace setloc::cli {
namespace {

constexpr int kMaxPixels = 8000;  // per side
constexpr double kMaxSigmaDeg = 180.0;
// The smallest deviation (degrees or metres): the precisions are the deviation times the geometry's
// factor, and 4.9e-324 degrees underflowed into a map of zeros.
constexpr double kMinSigma = 1e-100;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A perceptual-style sequential scale from pale yellow (t = 0, small values,
// good geometry) through orange, red and purple to near-black (t = 1): the
// lightness falls monotonically, so it also reads in grey.
Colour colour_scale(double t) {
  struct Stop {
    double t;
    double r, g, b;
  };
  static constexpr Stop kStops[] = {{0.00, 252, 252, 196}, {0.22, 250, 190, 100},
                                    {0.45, 232, 104, 48},  {0.68, 170, 30, 80},
                                    {0.86, 90, 12, 100},   {1.00, 16, 4, 32}};
  if (!(t > 0.0)) t = 0.0;  // NaN too
  if (t > 1.0) t = 1.0;
  std::size_t k = 1;
  while (k + 1 < std::size(kStops) && kStops[k].t < t) ++k;
  const Stop& a = kStops[k - 1];
  const Stop& b = kStops[k];
  const double u = (t - a.t) / (b.t - a.t);
  const auto mix = [u](double p, double q) {
    return static_cast<int>(std::lround(p + (q - p) * u));
  };
  return Colour::rgb8(mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b));
}

const char* quantity_name(GdopQuantity q) {
  switch (q) {
    case GdopQuantity::kDeterminant:
      return "gdop";
    case GdopQuantity::kPosition:
      return "position";
    case GdopQuantity::kHeading:
      return "heading";
  }
  return "gdop";
}

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

std::array<double, 4> default_region(const std::vector<planar::Point2>& b) {
  double x0 = b[0].x, x1 = b[0].x, y0 = b[0].y, y1 = b[0].y;
  for (const auto& p : b) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  // 50% larger, centred; a flat box (collinear beacons) gets a quarter of the
  // long side so that the map still shows both sides of the line.
  const double longest = std::max(x1 - x0, y1 - y0);
  const double w = 1.5 * std::max(x1 - x0, 0.25 * longest);
  const double h = 1.5 * std::max(y1 - y0, 0.25 * longest);
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  return {cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h};
}

struct Grid {
  int width = 0, height = 0;
  std::array<double, 4> region{};
};

Grid grid_of(const GdopOptions& o) {
  Grid r;
  r.region = o.region ? *o.region : default_region(o.beacons);
  const double w = r.region[2] - r.region[0], h = r.region[3] - r.region[1];
  if (o.width > 0) {
    r.width = o.width;
    r.height = o.height;
  } else if (o.resolution > 0.0) {
    r.width = static_cast<int>(std::min(std::ceil(w / o.resolution), 1e9));
    r.height = static_cast<int>(std::min(std::ceil(h / o.resolution), 1e9));
  } else {
    const double longest = std::max(w, h);
    r.width = std::max(2, static_cast<int>(std::lround(800.0 * w / longest)));
    r.height = std::max(2, static_cast<int>(std::lround(800.0 * h / longest)));
  }
  if (r.width < 2 || r.height < 2 || r.width > kMaxPixels || r.height > kMaxPixels) {
    throw InvalidInput(std::string(o.width > 0 ? "--size" : "--resolution") +
                       ": the map would be " + std::to_string(r.width) + " x " +
                       std::to_string(r.height) + " pixels (each side must be 2 to " +
                       std::to_string(kMaxPixels) + ")");
  }
  return r;
}

void check_options(const GdopOptions& o) {
  const int need = gdop::beacons_used(o.model);
  if (static_cast<int>(o.beacons.size()) < need) {
    throw InvalidInput("--beacons: --model " + std::string(gdop::to_string(o.model)) + " needs " +
                       std::to_string(need) + " beacons, got " + std::to_string(o.beacons.size()));
  }
  for (int i = 0; i < need; ++i) {
    for (int j = i + 1; j < need; ++j) {
      if (o.beacons[i].x == o.beacons[j].x && o.beacons[i].y == o.beacons[j].y) {
        throw InvalidInput("--beacons: beacons " + std::to_string(i + 1) + " and " +
                           std::to_string(j + 1) + " coincide");
      }
    }
  }
  // The closed forms multiply up to three distances: within this, none overflows.
  constexpr double kMaxCoordinate = 1e100;
  const auto too_far = [](double v) { return !(std::fabs(v) <= kMaxCoordinate); };
  for (const auto& b : o.beacons) {
    if (too_far(b.x) || too_far(b.y))
      throw InvalidInput("--beacons: coordinates must be finite and within +-1e100");
  }
  if (o.region) {
    const auto& r = *o.region;
    if (std::any_of(r.begin(), r.end(), too_far))
      throw InvalidInput("--region: coordinates must be finite and within +-1e100");
    if (!(r[2] > r[0] && r[3] > r[1])) {
      throw InvalidInput("--region: expected X0,Y0,X1,Y1 with X1 > X0 and Y1 > Y0");
    }
  }
  if (o.width > 0 && o.resolution > 0.0) {
    throw InvalidInput("--size and --resolution: give one of them, not both");
  }
  if (!(o.resolution >= 0.0) || !std::isfinite(o.resolution)) {
    throw InvalidInput("--resolution: must be a positive number (world units per pixel)");
  }
  const GdopQuantity q = o.quantity;
  if (q == GdopQuantity::kHeading && o.model != gdop::Model::kTriangulation) {
    throw InvalidInput("--quantity heading: only --model triangulation estimates the heading");
  }
  // Beyond half a turn a bearing's deviation means nothing, and the covariances overflow.
  if (!(o.sigma_deg >= kMinSigma && o.sigma_deg <= kMaxSigmaDeg)) {
    throw InvalidInput("--sigma-deg: must be a number of degrees from 1e-100 to 180, not " +
                       format_number(o.sigma_deg));
  }
  // A range sigma is a length, held to the scenes' bound on lengths: 1e308 overflowed into
  // pixels counted singular.
  if (!(o.sigma_range >= kMinSigma && o.sigma_range <= 1e9)) {
    throw InvalidInput("--sigma-range: must be a number of metres from 1e-100 to 1e9");
  }
  // The scale's ends within [1e-300, 1e300]: a decade beyond either stays a finite double (with
  // --scale-min 2e307 alone the other end, 10 times it, was inf and the ticks' loop never ended).
  if (o.scale_min && !(*o.scale_min >= 1e-300 && *o.scale_min <= 1e300)) {
    throw InvalidInput(
        "--scale-min: must be from 1e-300 to 1e300 (the colour scale is logarithmic)");
  }
  if (o.scale_max && !(*o.scale_max >= 1e-300 && *o.scale_max <= 1e300)) {
    throw InvalidInput(
        "--scale-max: must be from 1e-300 to 1e300 (the colour scale is logarithmic)");
  }
  if (o.scale_min && o.scale_max && !(*o.scale_max > *o.scale_min)) {
    throw InvalidInput("--scale-max: must be larger than --scale-min");
  }
}

double value_at(const GdopOptions& o, GdopQuantity q, const planar::Beacons& b,
                const planar::Point2& p) {
  if (q == GdopQuantity::kDeterminant) return gdop::model_gdop(o.model, b, p);
  const double sigma =
      o.model == gdop::Model::kRange ? o.sigma_range : planar::deg_to_rad(o.sigma_deg);
  const gdop::Precision pr = gdop::model_precision(o.model, b, p, sigma);
  return q == GdopQuantity::kPosition ? pr.position : planar::rad_to_deg(pr.heading);
}

// Order statistics of the finite values of a map: min, max and nearest-rank
// percentiles 1, 50, 99, by partial sorts on increasing ranks.
struct MapStats {
  double min = kInf, p1 = kInf, median = kInf, p99 = kInf, max = kInf;
  std::size_t singular = 0;  // pixels with no finite value
};

MapStats map_stats(const std::vector<double>& values) {
  MapStats s;
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values) {
    if (std::isfinite(x)) v.push_back(x);
  }
  s.singular = values.size() - v.size();
  if (v.empty()) return s;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  s.min = *lo;
  s.max = *hi;
  auto first = v.begin();
  for (auto [q, out] : {std::pair{1.0, &s.p1}, {50.0, &s.median}, {99.0, &s.p99}}) {
    const double r = std::ceil(q / 100.0 * static_cast<double>(v.size()));
    const auto nth = v.begin() + static_cast<std::ptrdiff_t>(std::max(r, 1.0)) - 1;
    std::nth_element(first, nth, v.end());
    *out = *nth;
    first = nth;
  }
  return s;
}

std::string title_of(const GdopOptions& o, GdopQuantity q) {
  char sigma[48] = "";
  if (q != GdopQuantity::kDeterminant) {
    if (o.model == gdop::Model::kRange) {
      std::snprintf(sigma, sizeof sigma, ", \u03c3 = %g", o.sigma_range);
    } else {
      std::snprintf(sigma, sizeof sigma, ", \u03c3 = %g\u00b0", o.sigma_deg);
    }
  }
  std::string what;
  switch (q) {
    case GdopQuantity::kDeterminant:
      what = o.model == gdop::Model::kRange     ? "GDOP |det H\u207b\u00b9| = 1/|sin \u03b8|"
             : o.model == gdop::Model::kBearing ? "GDOP |det H\u207b\u00b9| = r1 r2/|sin \u03b8|"
                                                : "GDOP |det H\u207b\u00b9|";
      break;
    case GdopQuantity::kPosition:
      what = "position SD (C_xx + C_yy)^1/2";
      break;
    default:
      what = "heading SD (\u00b0)";
      break;
  }
  return std::string(gdop::to_string(o.model)) + ": " + what + sigma;
}

}  // namespace

CLI::App* add_gdop_command(CLI::App& app, GdopOptions* options) {
  auto* cmd = app.add_subcommand(
      "gdop",
      "Map of the geometric dilution of precision (Kelly 2004) over a region, on a\n"
      "logarithmic colour scale (pale = precise, dark = imprecise), beacons marked.\n"
      "Models: range (two ranges, beacons 1-2): GDOP = |det H^-1| = 1/|sin theta|;\n"
      "bearing (two bearings, known heading, beacons 1-2): GDOP = r1 r2/|sin theta|;\n"
      "triangulation (three bearings, unknown heading, beacons 1-3): GDOP = |det H^-1|\n"
      "= r1 r2 r3/|r3 sin t12 + r1 sin t23 + r2 sin t31|. theta: angle between the lines of\n"
      "sight; further beacons are only drawn. The map is the GDOP unless\n"
      "--quantity position: sqrt(C_xx + C_yy) of C_x = sigma^2 H^-1 H^-T, or heading:\n"
      "sqrt(C_thth) in degrees (triangulation). Standard output: a one-row CSV summary\n"
      "(model,quantity,width,height,x0,y0,x1,y1,min,p1,median,p99,max,singular_pixels).");
  auto beacons_text = std::make_shared<std::string>();
  auto region_text = std::make_shared<std::string>();
  auto size_text = std::make_shared<std::string>();
  auto scale_min = std::make_shared<double>(0.0);
  auto scale_max = std::make_shared<double>(0.0);
  cmd->add_option("--beacons", *beacons_text, "Beacon positions X1,Y1,X2,Y2,...")->required();
  add_choice(cmd, "--model", &options->model,
             {{"range", gdop::Model::kRange},
              {"bearing", gdop::Model::kBearing},
              {"triangulation", gdop::Model::kTriangulation}},
             "range: two ranges; bearing: two bearings, known heading; triangulation: three "
             "bearings, unknown heading")
      ->required()
      ->default_str("");
  cmd->add_option("--out", options->out,
                  "Output file: PNG, or SVG or PDF when its name ends in .svg or .pdf")
      ->required()
      ->check(non_empty_name());
  auto* region = cmd->add_option(
      "--region", *region_text, "X0,Y0,X1,Y1 (default: the beacons' bounding box enlarged by 50%)");
  auto* size = cmd->add_option(
      "--size", *size_text,
      "W,H: the map's sample grid, W columns by H rows over the region, each from 2 to 8000 "
      "(default: 800 on the long side, in the region's aspect). The image draws each sample as a "
      "square of pixels "
      "(enlarged to 480 or more on the long side) and adds title, axes, colour bar and notes; "
      "a W:H other than the region's stretches the map");
  cmd->add_option("--resolution", options->resolution,
                  "World units per sample of the map's grid, instead of --size (0: from the size)")
      ->transform(decimal())
      ->excludes(size);
  add_choice(cmd, "--quantity", &options->quantity,
             {{"gdop", GdopQuantity::kDeterminant},
              {"position", GdopQuantity::kPosition},
              {"heading", GdopQuantity::kHeading}},
             "gdop: |det H^-1|, the default for every model; position, heading: standard "
             "deviations (sigma^2 H^-1 H^-T)");
  auto* sigma_deg =
      cmd->add_option("--sigma-deg", options->sigma_deg,
                      "Bearing standard deviation in degrees, for position and heading: from "
                      "1e-100 to 180")
          ->transform(
              decimal("must be a number of degrees from 1e-100 to 180", kMinSigma, kMaxSigmaDeg));
  auto* sigma_range =
      cmd->add_option("--sigma-range", options->sigma_range,
                      "Range standard deviation in metres, for --model range --quantity position: "
                      "from 1e-100 to 1e9")
          ->transform(decimal());
  auto* smin = cmd->add_option(
      "--scale-min", *scale_min,
      "Value at the pale end of the scale (default: 1st percentile; alone: the dark "
      "end is the 99th percentile when above it, else 10 times it)");
  smin->transform(decimal())->default_str("");
  auto* smax = cmd->add_option(
      "--scale-max", *scale_max,
      "Value at the dark end of the scale (default: 99th percentile; alone: the pale "
      "end is the 1st percentile when below it, else a tenth of it)");
  smax->transform(decimal())->default_str("");
  cmd->add_option("--compression", options->compression, "zlib level of the PNG, 0 to 9")
      ->transform(whole_number(0, 9, "must be a whole number from 0 to 9"));
  add_threads_option(cmd, &options->threads);
  cmd->final_callback([=] {
    const std::vector<double> b = parse_number_list(*beacons_text, "--beacons");
    if (b.size() % 2 != 0 || b.size() < 4) {
      throw InvalidInput(
          "--beacons: expected X1,Y1,X2,Y2,... (an even count, at least 4 numbers), "
          "got " +
          std::to_string(b.size()) + " numbers");
    }
    options->beacons.clear();
    for (std::size_t i = 0; i < b.size(); i += 2) options->beacons.push_back({b[i], b[i + 1]});
    if (region->count() > 0) {
      const std::vector<double> r = parse_number_list(*region_text, "--region");
      if (r.size() != 4) {
        throw InvalidInput("--region: expected 4 numbers X0,Y0,X1,Y1, got " +
                           std::to_string(r.size()));
      }
      options->region = std::array<double, 4>{r[0], r[1], r[2], r[3]};
    }
    if (size->count() > 0) {
      const std::vector<double> s = parse_number_list(*size_text, "--size");
      if (s.size() != 2 || s[0] != std::floor(s[0]) || s[1] != std::floor(s[1]) || s[0] < 2 ||
          s[1] < 2 || s[0] > kMaxPixels || s[1] > kMaxPixels) {
        throw InvalidInput("--size: expected W,H, two whole numbers of pixels from 2 to " +
                           std::to_string(kMaxPixels));
      }
      options->width = static_cast<int>(s[0]);
      options->height = static_cast<int>(s[1]);
    }
    if (smin->count() > 0) options->scale_min = *scale_min;
    if (smax->count() > 0) options->scale_max = *scale_max;
    // A deviation the map does not use is said, not dropped in silence (the map is the GDOP
    // unless --quantity says otherwise).
    const bool range = options->model == gdop::Model::kRange;
    const bool spread = options->quantity != GdopQuantity::kDeterminant;
    if (sigma_deg->count() > 0 && !(spread && !range))
      std::fprintf(stderr, "setloc gdop: warning: --sigma-deg is not used by %s\n",
                   spread ? "--model range (its deviation is --sigma-range)"
                          : "the GDOP map (--quantity gdop, the default)");
    if (sigma_range->count() > 0 && !(spread && range))
      std::fprintf(stderr, "setloc gdop: warning: --sigma-range is not used by %s\n",
                   range ? "the GDOP map (--quantity gdop, the default)"
                         : "bearing models (their deviation is --sigma-deg)");
  });
  return cmd;
}

constexpr double kLargestDouble = std::numeric_limits<double>::max();

std::pair<double, double> colour_scale_ends(const GdopOptions& o, double min, double p1,
                                            double p99) {
  double lo = o.scale_min.value_or(p1), hi = o.scale_max.value_or(p99);
  if (o.scale_max && !o.scale_min) {
    // --scale-max alone is kept, as --scale-min alone is: the pale end is P1 when below it,
    // else a decade below it.
    if (!(lo > 0.0) || !std::isfinite(lo) || !(lo < hi)) lo = hi / 10.0;
    if (!(lo > 0.0)) lo = hi;  // below the smallest double: one colour
  } else {
    if (!(lo > 0.0) || !std::isfinite(lo)) lo = std::isfinite(min) ? std::max(min, 1e-300) : 1.0;
    if (!(hi > lo) || !std::isfinite(hi)) hi = std::min(10.0 * lo, kLargestDouble);
  }
  return {lo, hi};
}

int run_gdop(const GdopOptions& o) {
  check_options(o);
  const Grid r = grid_of(o);
  const ThreadLimit limit(o.threads);
  const GdopQuantity q = o.quantity;
  planar::Beacons b{};
  for (int i = 0; i < gdop::beacons_used(o.model); ++i) b[i] = o.beacons[i];

  // Pixel centres; row 0 at the top.
  const double dx = (r.region[2] - r.region[0]) / r.width;
  const double dy = (r.region[3] - r.region[1]) / r.height;
  const std::size_t w = static_cast<std::size_t>(r.width), h = static_cast<std::size_t>(r.height);
  std::vector<double> values(w * h);
  sivia::for_chunks(h, 8, [&](std::size_t first_row, std::size_t end_row) {
    for (std::size_t j = first_row; j != end_row; ++j) {
      const double y = r.region[3] - (static_cast<double>(j) + 0.5) * dy;
      for (std::size_t i = 0; i < w; ++i) {
        const double x = r.region[0] + (static_cast<double>(i) + 0.5) * dx;
        values[j * w + i] = value_at(o, q, b, {x, y});
      }
    }
  });

  const MapStats st = map_stats(values);
  const std::pair<double, double> ends = colour_scale_ends(o, st.min, st.p1, st.p99);
  const double lo = ends.first, hi = ends.second;
  const double log_lo = std::log10(lo);
  const double log_span = hi > lo ? std::log10(hi) - log_lo : 1.0;
  const auto t_of = [&](double v) {
    if (!(v > 0.0)) return std::isnan(v) ? 1.0 : 0.0;
    return std::clamp((std::log10(v) - log_lo) / log_span, 0.0, 1.0);
  };

  MapFigure map;
  map.raster = Raster(r.width, r.height);
  for (std::size_t j = 0; j < h; ++j) {
    for (std::size_t i = 0; i < w; ++i) {
      const Colour c = colour_scale(t_of(values[j * w + i]));
      map.raster.set(static_cast<int>(i), static_cast<int>(j),
                     static_cast<std::uint8_t>(std::lround(255 * c.r)),
                     static_cast<std::uint8_t>(std::lround(255 * c.g)),
                     static_cast<std::uint8_t>(std::lround(255 * c.b)));
    }
  }
  map.x0 = r.region[0], map.x1 = r.region[2], map.y0 = r.region[1], map.y1 = r.region[3];
  map.bar.title = q == GdopQuantity::kHeading    ? "SD (\u00b0)"
                  : q == GdopQuantity::kPosition ? "SD"
                                                 : "GDOP";
  map.bar.colour = colour_scale;
  // Powers of ten, or 1-2-5 steps when the scale spans less than two decades.
  for (double mult : {1.0, 2.0, 5.0}) {
    for (double e = std::floor(log_lo); e <= std::ceil(log_lo + log_span); e += 1.0) {
      const double v = mult * std::pow(10.0, e);
      const double t = (std::log10(v) - log_lo) / log_span;
      if (t >= -1e-9 && t <= 1.0 + 1e-9)
        map.bar.ticks.push_back({std::clamp(t, 0.0, 1.0), short_number(v)});
    }
    if (log_span > 2.0) break;
  }
  if (map.bar.ticks.size() < 2) map.bar.ticks = {{0.0, short_number(lo)}, {1.0, short_number(hi)}};
  map.notes = {
      "Log scale clipped to [" + short_number(lo) + ", " + short_number(hi) + "] " +
          (o.scale_min || o.scale_max ? "(set by --scale-min, --scale-max)" : "(P1 to P99)") +
          "; darkest also singular",
      "Median " + short_number(st.median) +
          (static_cast<int>(o.beacons.size()) > gdop::beacons_used(o.model)
               ? "; beacons in brackets are drawn, not used"
               : "")};
  for (std::size_t i = 0; i < o.beacons.size(); ++i) {
    const bool used = static_cast<int>(i) < gdop::beacons_used(o.model);
    const std::string name = "B" + std::to_string(i + 1);
    map.markers.push_back({o.beacons[i].x, o.beacons[i].y, used ? name : "(" + name + ")"});
  }
  map.title = title_of(o, q);
  try {
    write_map(map, o.out, format_of(o.out, FigureFormat::kPng), {false, o.compression});
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("--out: ") + e.what());
  }

  std::printf("model,quantity,width,height,x0,y0,x1,y1,min,p1,median,p99,max,singular_pixels\n");
  std::printf("%s,%s,%d,%d,%s,%s,%s,%s,%s,%s,%s,%s,%s,%zu\n", gdop::to_string(o.model),
              quantity_name(q), r.width, r.height, format_number(r.region[0]).c_str(),
              format_number(r.region[1]).c_str(), format_number(r.region[2]).c_str(),
              format_number(r.region[3]).c_str(), format_number(st.min).c_str(),
              format_number(st.p1).c_str(), format_number(st.median).c_str(),
              format_number(st.p99).c_str(), format_number(st.max).c_str(), st.singular);
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace setloc::cli
