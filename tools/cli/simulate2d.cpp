// The command's part of simulate2d: options, figures, the summary table. The maps and their
// statistics come from the library (setloc/sim/).
#include "cli/simulate2d.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/choice.hpp"
#include "cli/common.hpp"
#include "cli/exit_codes.hpp"
#include "cli/map_figure.hpp"
#include "setloc/sim/zone_statistics.hpp"
#include "sivia/parallel.hpp"

namespace setloc::cli {
namespace {

// All five maps are held at once (sim::ErrorMaps), 9 bytes per point each: 180 MB at the limit.
constexpr int kMaxPointsPerSide = 2001;
constexpr std::size_t kConfigs = sim::kStudyConfigurationCount;

std::string format_number(double v) {
  if (std::isinf(v)) return "inf";
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

// An error read from a float map: 7 significant digits are all it holds.
std::string format_error(double v) {
  if (std::isinf(v)) return "inf";
  char text[40];
  std::snprintf(text, sizeof text, "%.7g", v);
  return text;
}

std::string percentile_name(double p) {
  char text[16];
  std::snprintf(text, sizeof text, "P%g", p);
  return text;
}

// Grey map, darker = larger: white at 0, black from the clip up and where there is no fix.
MapFigure error_figure(const sim::StudyConfiguration& c, const sim::ErrorMaps& maps,
                       const std::vector<float>& e, const sim::ErrorStatistics& s,
                       const Simulate2dOptions& o, const char* what, const char* unit) {
  const int n = maps.n;
  MapFigure map;
  map.raster = Raster(n, n);
  const double per_unit = 255.0 / s.clip;
  for (int j = 0; j < n; ++j) {
    const float* src = e.data() + static_cast<std::size_t>(j) * n;
    for (int i = 0; i < n; ++i) {
      // NaN (no fix) fails the comparison and is black too.
      const double darkness = src[i] * per_unit;
      const auto v =
          darkness < 255.0 ? static_cast<std::uint8_t>(255.5 - darkness) : std::uint8_t{0};
      map.raster.set(i, n - 1 - j, v, v, v);
    }
  }
  const double last = (n - 1) * o.model.step;
  map.x0 = map.y0 = -0.5 * o.model.step;
  map.x1 = map.y1 = last + 0.5 * o.model.step;
  for (int k = 0; k < 3; ++k) {
    map.markers.push_back({c.beacons[k].x, c.beacons[k].y, "B" + std::to_string(k + 1)});
  }
  map.bar.title = std::string("error") + (unit[0] ? std::string(" (") + unit + ")" : "");
  map.bar.colour = [](double t) { return Colour{1.0 - t, 1.0 - t, 1.0 - t}; };
  for (double v : nice_ticks(0.0, s.clip, 5)) {
    if (v <= s.clip * (1.0 + 1e-12)) map.bar.ticks.push_back({v / s.clip, short_number(v)});
  }
  if (map.bar.ticks.empty() || map.bar.ticks.back().value < 0.92) {
    map.bar.ticks.push_back({1.0, short_number(s.clip)});
  }
  map.bar.ticks.back().label = "\u2265 " + map.bar.ticks.back().label;
  map.notes = {
      "Scale clipped at " + percentile_name(o.clip_percentile) + " = " + short_number(s.clip) +
          "; black: clipped or no fix (" + std::to_string(s.no_fix) + " points without a fix)",
      "Median " + short_number(s.median) + ", max " + short_number(s.max) + "; beacons B1, B2, B3"};
  char resolution[32];
  std::snprintf(resolution, sizeof resolution, "%g", o.model.resolution_deg);
  map.title = std::string(c.name) + ": " + what + " (" +
              (o.model.method == planar::Method::kGgt ? "GGT" : "ToTal") + ", " + resolution +
              "\u00b0 goniometer)";
  return map;
}

struct Row {
  sim::ErrorStatistics position, orientation;
  // By zone (kNear, kFar): the medians of the position and orientation errors.
  sim::ErrorStatistics position_near, position_far, orientation_near, orientation_far;
};

void summarise_row(const sim::ErrorMaps& m, double clip_percentile, bool position, Row* row) {
  const std::array<sim::ErrorStatistics, 3> s =
      sim::zone_statistics(position ? m.position : m.orientation_deg, m.zone, clip_percentile);
  (position ? row->position : row->orientation) = s[0];
  (position ? row->position_near : row->orientation_near) = s[1];
  (position ? row->position_far : row->orientation_far) = s[2];
}

std::string summary_header() {
  return "config,points,median_position_error,p95_position_error,median_orientation_error_deg,"
         "p99_position_error,max_position_error,p95_orientation_error_deg,"
         "p99_orientation_error_deg,max_orientation_error_deg,singular,position_clip,"
         "orientation_clip_deg,near_points,singular_near,median_position_error_near,"
         "median_orientation_error_deg_near,far_points,median_position_error_far,"
         "median_orientation_error_deg_far,x1,y1,x2,y2,x3,y3,step,resolution_deg,seed,method\n";
}

std::string summary_row(const sim::StudyConfiguration& c, const Row& r,
                        const Simulate2dOptions& o) {
  std::string line = c.name;
  const auto add = [&line](const std::string& v) {
    line.push_back(',');
    line.append(v);
  };
  add(std::to_string(r.position.points));
  add(format_error(r.position.median));
  add(format_error(r.position.p95));
  add(format_error(r.orientation.median));
  add(format_error(r.position.p99));
  add(format_error(r.position.max));
  add(format_error(r.orientation.p95));
  add(format_error(r.orientation.p99));
  add(format_error(r.orientation.max));
  add(std::to_string(r.position.no_fix));
  add(format_error(r.position.clip));
  add(format_error(r.orientation.clip));
  // A zone without points has no median: an empty field, as a missing value is elsewhere.
  const auto add_median = [&add](const sim::ErrorStatistics& s) {
    add(s.points == 0 ? std::string() : format_error(s.median));
  };
  add(std::to_string(r.position_near.points));
  add(std::to_string(r.position_near.no_fix));
  add_median(r.position_near);
  add_median(r.orientation_near);
  add(std::to_string(r.position_far.points));
  add_median(r.position_far);
  add_median(r.orientation_far);
  for (const planar::Point2& p : c.beacons) {
    add(format_number(p.x));
    add(format_number(p.y));
  }
  add(format_number(o.model.step));
  add(format_number(o.model.resolution_deg));
  add(std::to_string(o.model.seed));
  add(planar::to_string(o.model.method));
  line.push_back('\n');
  return line;
}

void check_options(const Simulate2dOptions& o) {
  if (!(o.model.step > 0.0) || !std::isfinite(o.model.step)) {
    throw InvalidInput("--step: must be a positive number, got " + format_number(o.model.step));
  }
  if (!(o.model.side > 0.0) || !std::isfinite(o.model.side)) {
    throw InvalidInput("--side: must be a positive number, got " + format_number(o.model.side));
  }
  if (o.model.side / o.model.step + 1.0 > kMaxPointsPerSide) {
    throw InvalidInput("--step: " + format_number(o.model.step) + " gives more than " +
                       std::to_string(kMaxPointsPerSide) + " points per side of " +
                       format_number(o.model.side));
  }
  if (!(o.model.resolution_deg >= 0.0) || !std::isfinite(o.model.resolution_deg)) {
    throw InvalidInput("--resolution-deg: must be 0 or positive, got " +
                       format_number(o.model.resolution_deg));
  }
  if (!(o.clip_percentile > 0.0 && o.clip_percentile <= 100.0)) {
    throw InvalidInput("--clip-percentile: must be in (0, 100], got " +
                       format_number(o.clip_percentile));
  }
}

}  // namespace

CLI::App* add_simulate2d_command(CLI::App& app, Simulate2dOptions* options) {
  std::string configs;
  for (const sim::StudyConfiguration& c : sim::kStudyConfigurations) {
    char beacons[96];
    std::snprintf(beacons, sizeof beacons, "(%g,%g) (%g,%g) (%g,%g)", c.beacons[0].x,
                  c.beacons[0].y, c.beacons[1].x, c.beacons[1].y, c.beacons[2].x, c.beacons[2].y);
    configs +=
        "\n  " + std::string(c.name) + ": " + c.description + "; beacons 1, 2, 3 at " + beacons;
  }
  auto* cmd = app.add_subcommand(
      "simulate2d",
      "The simulation study of the improved GGT (Esteves, Carvalho & Couto 2006, Section IV;\n"
      "see docs/references.md): a robot at every point (i step, j step) of the square\n"
      "[0,SIDE]^2 (SIDE 100; at most 2001 points a side) with a random heading (seeded, the\n"
      "same for any --threads; uniform in (-180, 180]) measures the bearings of three\n"
      "beacons, rounds them to the goniometer resolution and computes its pose. Position\n"
      "error = distance from the true position;\n"
      "orientation error = |computed - true heading| in degrees. Writes, per configuration\n"
      "NAME, DIR/NAME-position.png and DIR/NAME-orientation.png (grey maps, darker = larger\n"
      "error; the scale saturates at the --clip-percentile of the errors; points without a\n"
      "fix are black), and DIR/summary.csv (also printed on standard output): one row per\n"
      "configuration, percentiles by nearest rank over all points with no-fix points ranked\n"
      "above every error, `singular` the number of points without a fix; the *_near and\n"
      "*_far medians are over the points within 0.02 side of the circle through the beacons\n"
      "(the line of collinear beacons) and farther than 0.1 side from it (empty when the\n"
      "zone has no point).\n"
      "Configurations (NAME):" +
          configs);
  cmd->add_option("--out", options->out_dir, "Output directory (created if missing)")
      ->required()
      ->check(non_empty_name());
  cmd->add_option("--step", options->model.step, "Grid spacing (0.1: 1001 x 1001 points)")
      ->transform(decimal());
  cmd->add_option("--resolution-deg", options->model.resolution_deg,
                  "Goniometer resolution in degrees: bearings in [0, 360) are rounded to a "
                  "multiple of it (0: exact bearings)")
      ->transform(decimal());
  cmd->add_option("--seed", options->model.seed, "Seed of the random headings")
      ->transform(whole_number(0, UINT64_MAX, "must be a whole number >= 0"));
  add_choice(cmd, "--method", &options->model.method,
             {std::begin(planar::kMethodNames), std::end(planar::kMethodNames)},
             "ggt: improved Generalized Geometric Triangulation; total: ToTal");
  cmd->add_option("--side", options->model.side, "Side of the square")->transform(decimal());
  cmd->add_option("--clip-percentile", options->clip_percentile,
                  "Percentile of the errors (over points with a fix) where the grey scale "
                  "saturates")
      ->transform(decimal());
  cmd->add_option("--compression", options->compression, "zlib level of the PNGs, 0 to 9")
      ->transform(whole_number(0, 9, "must be a whole number from 0 to 9"));
  add_threads_option(cmd, &options->threads);
  return cmd;
}

int run_simulate2d(const Simulate2dOptions& o) {
  check_options(o);
  const ThreadLimit limit(o.threads);
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) {
    throw InvalidInput("--out: cannot create directory " + o.out_dir + ": " +
                       (ec ? ec.message() : std::string("a file of that name exists")));
  }
  const std::string summary_path = (fs::path(o.out_dir) / "summary.csv").string();
  FilePtr summary(std::fopen(summary_path.c_str(), "wb"));
  if (!summary) {
    throw InvalidInput("--out: cannot write " + summary_path + ": " + std::strerror(errno));
  }
  const bool progress = isatty(fileno(stderr)) != 0;
  if (progress) {
    std::fprintf(stderr, "simulate2d: %zu configurations x %d x %d points...", kConfigs,
                 sim::points_per_side(o.model), sim::points_per_side(o.model));
  }
  const std::array<sim::ErrorMaps, kConfigs> maps = sim::simulate2d(o.model);
  if (progress) std::fprintf(stderr, " maps...");
  // Ten independent jobs: statistics, figure and PNG of each map.
  std::array<Row, kConfigs> rows;
  sivia::for_each_index(2 * kConfigs, [&](std::size_t job) {
    const std::size_t c = job / 2;
    const bool position = job % 2 == 0;
    const sim::StudyConfiguration& config = sim::kStudyConfigurations[c];
    const sim::ErrorMaps& m = maps[c];
    summarise_row(m, o.clip_percentile, position, &rows[c]);
    const std::string stem = (fs::path(o.out_dir) / config.name).string();
    if (position) {
      write_map(error_figure(config, m, m.position, rows[c].position, o, "position error", ""),
                stem + "-position.png", FigureFormat::kPng, {true, o.compression});
    } else {
      write_map(error_figure(config, m, m.orientation_deg, rows[c].orientation, o,
                             "orientation error", "\u00b0"),
                stem + "-orientation.png", FigureFormat::kPng, {true, o.compression});
    }
  });
  std::string table = summary_header();
  for (std::size_t c = 0; c < kConfigs; ++c) {
    table += summary_row(sim::kStudyConfigurations[c], rows[c], o);
  }
  if (progress) std::fprintf(stderr, " done\n");
  if (std::fwrite(table.data(), 1, table.size(), summary.get()) != table.size() ||
      std::fflush(summary.get()) != 0) {
    throw InvalidInput("--out: cannot write " + summary_path + ": " + std::strerror(errno));
  }
  std::fwrite(table.data(), 1, table.size(), stdout);
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace setloc::cli
