// Each point's heading comes from a hash of (seed, point index), so the maps
// do not depend on the thread count or the scheduling; the same point has the
// same heading in every configuration, so the maps differ by geometry alone.
#include "cli/simulate2d.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/choice.hpp"
#include "cli/common.hpp"
#include "cli/exit_codes.hpp"
#include "cli/map_figure.hpp"
#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"

namespace setloc::cli {
namespace {

// All five maps are held at once, 9 bytes per point each: 180 MB at the limit.
constexpr int kMaxPointsPerSide = 2001;
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in (-pi, pi], from the point's own generator state.
double heading_of(std::uint64_t seed, std::uint64_t index) {
  const std::uint64_t h = splitmix64(splitmix64(seed) ^ index);
  const double u = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
  return std::numbers::pi - 2.0 * std::numbers::pi * u;
}

int points_per_side(const Simulate2dOptions& o) {
  return static_cast<int>(std::floor(o.side / o.step * (1.0 + 1e-12))) + 1;
}

// Errors per point, row-major from y = 0 upwards; NaN where there is no fix.
// Stored as float (relative precision 6e-8, far below the rounding errors of
// any goniometer) to halve the memory the five maps are written to.
struct ErrorMaps {
  int n = 0;
  std::vector<float> position;
  std::vector<float> orientation_deg;
  std::vector<std::uint8_t> zone;  // Zone of each point
};

// Where a point lies relative to the singular set (the circle through the
// beacons, or their line): near = within kNear * side, far = beyond kFar * side.
enum Zone : std::uint8_t { kBetween = 0, kNear = 1, kFar = 2 };
constexpr double kNearFraction = 0.02;
constexpr double kFarFraction = 0.10;

// Distance to the circle through three non-collinear beacons or to the line of
// three collinear ones.
class SingularSet {
 public:
  // The beacons are sorted first so that relabelling them gives the same distances.
  explicit SingularSet(planar::Beacons b) {
    std::sort(b.begin(), b.end(), [](const planar::Point2& p, const planar::Point2& q) {
      return p.x < q.x || (p.x == q.x && p.y < q.y);
    });
    const double ax = b[1].x - b[0].x, ay = b[1].y - b[0].y;
    const double bx = b[2].x - b[0].x, by = b[2].y - b[0].y;
    const double d = 2.0 * (ax * by - ay * bx);
    const double scale2 = std::max(ax * ax + ay * ay, bx * bx + by * by);
    line_ = std::fabs(d) <= 1e-12 * scale2;
    if (line_) {
      const double far_x = ax * ax + ay * ay >= bx * bx + by * by ? ax : bx;
      const double far_y = ax * ax + ay * ay >= bx * bx + by * by ? ay : by;
      const double len = std::hypot(far_x, far_y);
      ox_ = b[0].x;
      oy_ = b[0].y;
      nx_ = -far_y / len;
      ny_ = far_x / len;
    } else {
      const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by;
      ox_ = b[0].x + (by * a2 - ay * b2) / d;
      oy_ = b[0].y + (ax * b2 - bx * a2) / d;
      radius_ = std::hypot(ox_ - b[0].x, oy_ - b[0].y);
    }
  }
  double distance(double x, double y) const {
    if (line_) return std::fabs((x - ox_) * nx_ + (y - oy_) * ny_);
    const double dx = x - ox_, dy = y - oy_;
    return std::fabs(std::sqrt(dx * dx + dy * dy) - radius_);
  }

 private:
  bool line_ = false;
  double ox_ = 0, oy_ = 0, nx_ = 0, ny_ = 0, radius_ = 0;
};

// A goniometer of resolution rho (degrees): it reports the angle in [0, 360)
// rounded to the nearest multiple of rho (ties to even); rho = 0 reports it exactly.
class Goniometer {
 public:
  explicit Goniometer(double rho_deg)
      : rho_(rho_deg),
        per_rho_(rho_deg > 0.0 ? 1.0 / rho_deg : 0.0),
        rounds_(rho_deg > 0.0 && 360.0 * per_rho_ < 0x1.0p51) {}

  // angle_rad: a direction minus a heading, in (-2 pi, 2 pi).
  double measure(double angle_rad) const {
    double deg = planar::rad_to_deg(angle_rad);
    if (deg < 0.0) deg += 360.0;
    if (deg >= 360.0) deg -= 360.0;
    if (rounds_) {
      // Round to nearest by adding and removing 1.5 * 2^52 (|deg / rho| < 2^51):
      // the current rounding mode, as nearbyint, without the library call.
      constexpr double kShift = 0x1.8p52;
      const double shifted = deg * per_rho_ + kShift;
      deg = (shifted - kShift) * rho_;
    }
    return planar::deg_to_rad(deg);
  }

 private:
  double rho_, per_rho_;
  bool rounds_;
};

constexpr std::size_t kConfigs = kStudyConfigurations.size();

// The distinct beacon positions of the study (the configurations relabel two
// sets of three), and for each configuration and label the position's index.
struct BeaconSites {
  std::vector<planar::Point2> sites;
  std::array<std::array<std::size_t, 3>, kConfigs> index{};
};

BeaconSites beacon_sites() {
  BeaconSites s;
  for (std::size_t c = 0; c < kConfigs; ++c) {
    for (std::size_t k = 0; k < 3; ++k) {
      const planar::Point2& b = kStudyConfigurations[c].beacons[k];
      std::size_t i = 0;
      while (i < s.sites.size() && !(s.sites[i].x == b.x && s.sites[i].y == b.y)) ++i;
      if (i == s.sites.size()) s.sites.push_back(b);
      s.index[c][k] = i;
    }
  }
  return s;
}

// All five configurations in one pass over the points: a point's heading and
// each beacon's measured bearing are drawn once and shared by the
// configurations that place a beacon there, so a configuration's results are
// the same as if it were simulated alone.
void simulate(const Simulate2dOptions& o, std::array<ErrorMaps, kConfigs>* maps) {
  const int n_side = points_per_side(o);
  const std::size_t n = static_cast<std::size_t>(n_side);
  std::vector<SingularSet> singular;
  for (std::size_t c = 0; c < kConfigs; ++c) {
    ErrorMaps& m = (*maps)[c];
    m.n = n_side;
    m.position.resize(n * n);
    m.orientation_deg.resize(n * n);
    m.zone.resize(n * n);
    singular.emplace_back(kStudyConfigurations[c].beacons);
  }
  const BeaconSites sites = beacon_sites();
  const double near = kNearFraction * o.side, far = kFarFraction * o.side;
  const bool ggt = o.method == PlanarMethod::kGgt;
  const Goniometer goniometer(o.resolution_deg);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2), [&](const auto& rows) {
    std::vector<double> measured(sites.sites.size());
    for (std::size_t j = rows.begin(); j != rows.end(); ++j) {
      const double y = static_cast<double>(j) * o.step;
      for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i) * o.step;
        const std::size_t index = j * n + i;
        const double theta = heading_of(o.seed, index);
        for (std::size_t s = 0; s < measured.size(); ++s) {
          const planar::Point2& b = sites.sites[s];
          measured[s] = goniometer.measure(std::atan2(b.y - y, b.x - x) - theta);
        }
        for (std::size_t c = 0; c < kConfigs; ++c) {
          ErrorMaps& m = (*maps)[c];
          const double to_singular = singular[c].distance(x, y);
          m.zone[index] = to_singular <= near ? kNear : to_singular > far ? kFar : kBetween;
          const planar::Beacons& b = kStudyConfigurations[c].beacons;
          const planar::Bearings z = {measured[sites.index[c][0]], measured[sites.index[c][1]],
                                      measured[sites.index[c][2]]};
          const planar::Fix f = ggt ? planar::ggt(b, z) : planar::total(b, z);
          if (f.status == planar::FixStatus::kOk) {
            const double ex = f.x - x, ey = f.y - y;
            m.position[index] = static_cast<float>(std::sqrt(ex * ex + ey * ey));
            m.orientation_deg[index] = static_cast<float>(
                std::fabs(planar::rad_to_deg(planar::wrap_angle(f.theta - theta))));
          } else {
            m.position[index] = kNaNf;
            m.orientation_deg[index] = kNaNf;
          }
        }
      }
    }
  });
}

struct Stats {
  std::size_t points = 0;
  std::size_t no_fix = 0;
  double median = 0, p95 = 0, p99 = 0, max = 0;  // no-fix points ranked above every error
  double clip = 0;                               // the colour scale's top
};

// Exact order statistics of one error map, over all points or the points of
// one zone, without copying the map: the IEEE pattern of a float x >= 0
// orders like x, so a histogram of its top 16 bits (one per zone, one pass)
// finds the bucket of each wanted rank, and a second pass gathers only those
// few buckets for a partial sort.
class ZoneStatistics {
  static constexpr int kAll = -1;

 public:
  ZoneStatistics(const std::vector<float>& values, const std::vector<std::uint8_t>& zone)
      : values_(values), zone_(zone) {
    for (auto& h : histogram_) h.assign(std::size_t{1} << 16, 0);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const float e = values[i];
      const int z = zone[i];
      ++points_[z];
      if (std::isnan(e)) {
        ++no_fix_[z];
        continue;
      }
      assert(e >= 0.0f);
      ++histogram_[z][key(e)];
      max_[z] = std::max(max_[z], static_cast<double>(e));
    }
  }

  // Nearest-rank percentiles over all points, the kNear and the kFar points, a
  // no-fix point counting as +inf; max and the colour clip over the points
  // with a fix. One pass over the map for the three.
  std::array<Stats, 3> summarise(double clip_percentile) const {
    constexpr int kGroups[3] = {kAll, kNear, kFar};
    std::array<Stats, 3> stats;
    std::vector<Wanted> wanted;
    for (int g = 0; g < 3; ++g) {
      Stats& s = stats[g];
      double max = 0.0;
      for (int z = 0; z < kZones; ++z) {
        if (kGroups[g] != kAll && z != kGroups[g]) continue;
        s.points += points_[z];
        s.no_fix += no_fix_[z];
        max = std::max(max, max_[z]);
      }
      const std::size_t with_fix = s.points - s.no_fix;
      s.max = with_fix > 0 ? max : kInf;
      double* out[] = {&s.median, &s.p95, &s.p99, &s.clip};
      const std::size_t ranks[] = {rank(50, s.points), rank(95, s.points), rank(99, s.points),
                                   rank(clip_percentile, with_fix)};
      for (int k = 0; k < 4; ++k) {
        if (ranks[k] >= with_fix) {
          *out[k] = kInf;
          continue;
        }
        Wanted w{kGroups[g], 0, 0, out[k]};
        std::size_t below = 0;
        while (below + count(w.zone, w.bucket) <= ranks[k]) below += count(w.zone, w.bucket++);
        w.offset = ranks[k] - below;
        wanted.push_back(w);
      }
    }
    gather_and_select(&wanted);
    for (Stats& s : stats) {
      if (!(s.clip > 0.0) || !std::isfinite(s.clip)) {
        s.clip = std::isfinite(s.max) && s.max > 0.0 ? s.max : 1.0;
      }
    }
    return stats;
  }

 private:
  static constexpr int kZones = 3;

  struct Wanted {
    int zone;              // kAll or a Zone
    std::uint32_t bucket;  // of the rank
    std::size_t offset;    // the rank within the bucket
    double* out;
  };

  static std::uint32_t key(float e) { return std::bit_cast<std::uint32_t>(e) >> 16; }
  static std::size_t rank(double q, std::size_t count) {
    const double r = std::ceil(q / 100.0 * static_cast<double>(count));
    return static_cast<std::size_t>(std::max(r, 1.0)) - 1;
  }

  // The values of each wanted (zone, bucket), one pass, then a partial sort each.
  void gather_and_select(std::vector<Wanted>* wanted) const {
    if (wanted->empty()) return;
    std::vector<bool> is_wanted(std::size_t{1} << 16);
    std::vector<std::vector<float>> members(wanted->size());
    for (std::size_t k = 0; k < wanted->size(); ++k) {
      const Wanted& w = (*wanted)[k];
      is_wanted[w.bucket] = true;
      members[k].reserve(count(w.zone, w.bucket));
    }
    for (std::size_t i = 0; i < values_.size(); ++i) {
      const float e = values_[i];
      if (std::isnan(e)) continue;
      const std::uint32_t b = key(e);
      if (!is_wanted[b]) continue;
      for (std::size_t k = 0; k < wanted->size(); ++k) {
        const Wanted& w = (*wanted)[k];
        if (w.bucket == b && (w.zone == kAll || w.zone == zone_[i])) members[k].push_back(e);
      }
    }
    for (std::size_t k = 0; k < wanted->size(); ++k) {
      const Wanted& w = (*wanted)[k];
      std::vector<float>& m = members[k];
      const auto nth = m.begin() + static_cast<std::ptrdiff_t>(w.offset);
      std::nth_element(m.begin(), nth, m.end());
      *w.out = *nth;
    }
  }

  std::size_t count(int zone, std::uint32_t b) const {
    if (zone != kAll) return histogram_[zone][b];
    return histogram_[0][b] + histogram_[1][b] + histogram_[2][b];
  }

  const std::vector<float>& values_;
  const std::vector<std::uint8_t>& zone_;
  std::array<std::vector<std::size_t>, kZones> histogram_;
  std::array<std::size_t, kZones> points_{}, no_fix_{};
  std::array<double, kZones> max_{};
};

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
MapFigure error_figure(const StudyConfiguration& c, const ErrorMaps& maps,
                       const std::vector<float>& e, const Stats& s, const Simulate2dOptions& o,
                       const char* what, const char* unit) {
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
  const double last = (n - 1) * o.step;
  map.x0 = map.y0 = -0.5 * o.step;
  map.x1 = map.y1 = last + 0.5 * o.step;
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
  std::snprintf(resolution, sizeof resolution, "%g", o.resolution_deg);
  map.title = std::string(c.name) + ": " + what + " (" +
              (o.method == PlanarMethod::kGgt ? "GGT" : "ToTal") + ", " + resolution +
              "\u00b0 goniometer)";
  return map;
}

struct Row {
  Stats position, orientation;
  // By zone (kNear, kFar): the medians of the position and orientation errors.
  Stats position_near, position_far, orientation_near, orientation_far;
};

void summarise_row(const ErrorMaps& m, double clip_percentile, bool position, Row* row) {
  const ZoneStatistics zones(position ? m.position : m.orientation_deg, m.zone);
  const std::array<Stats, 3> s = zones.summarise(clip_percentile);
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

std::string summary_row(const StudyConfiguration& c, const Row& r, const Simulate2dOptions& o) {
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
  add(std::to_string(r.position_near.points));
  add(std::to_string(r.position_near.no_fix));
  add(format_error(r.position_near.median));
  add(format_error(r.orientation_near.median));
  add(std::to_string(r.position_far.points));
  add(format_error(r.position_far.median));
  add(format_error(r.orientation_far.median));
  for (const planar::Point2& p : c.beacons) {
    add(format_number(p.x));
    add(format_number(p.y));
  }
  add(format_number(o.step));
  add(format_number(o.resolution_deg));
  add(std::to_string(o.seed));
  add(o.method == PlanarMethod::kGgt ? "ggt" : "total");
  line.push_back('\n');
  return line;
}

void check_options(const Simulate2dOptions& o) {
  if (!(o.step > 0.0) || !std::isfinite(o.step)) {
    throw InvalidInput("--step: must be a positive number, got " + format_number(o.step));
  }
  if (!(o.side > 0.0) || !std::isfinite(o.side)) {
    throw InvalidInput("--side: must be a positive number, got " + format_number(o.side));
  }
  if (o.side / o.step + 1.0 > kMaxPointsPerSide) {
    throw InvalidInput("--step: " + format_number(o.step) + " gives more than " +
                       std::to_string(kMaxPointsPerSide) + " points per side of " +
                       format_number(o.side));
  }
  if (!(o.resolution_deg >= 0.0) || !std::isfinite(o.resolution_deg)) {
    throw InvalidInput("--resolution-deg: must be 0 or positive, got " +
                       format_number(o.resolution_deg));
  }
  if (!(o.clip_percentile > 0.0 && o.clip_percentile <= 100.0)) {
    throw InvalidInput("--clip-percentile: must be in (0, 100], got " +
                       format_number(o.clip_percentile));
  }
}

}  // namespace

CLI::App* add_simulate2d_command(CLI::App& app, Simulate2dOptions* options) {
  std::string configs;
  for (const StudyConfiguration& c : kStudyConfigurations) {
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
      "(the line of collinear beacons) and farther than 0.1 side from it.\n"
      "Configurations (NAME):" +
          configs);
  cmd->add_option("--out", options->out_dir, "Output directory (created if missing)")->required();
  cmd->add_option("--step", options->step, "Grid spacing (0.1: 1001 x 1001 points)");
  cmd->add_option("--resolution-deg", options->resolution_deg,
                  "Goniometer resolution in degrees: bearings in [0, 360) are rounded to a "
                  "multiple of it (0: exact bearings)");
  cmd->add_option("--seed", options->seed, "Seed of the random headings");
  add_choice(cmd, "--method", &options->method,
             {{"ggt", PlanarMethod::kGgt}, {"total", PlanarMethod::kTotal}},
             "ggt: improved Generalized Geometric Triangulation; total: ToTal");
  cmd->add_option("--side", options->side, "Side of the square");
  cmd->add_option("--clip-percentile", options->clip_percentile,
                  "Percentile of the errors (over points with a fix) where the grey scale "
                  "saturates");
  cmd->add_option("--compression", options->compression, "zlib level of the PNGs")
      ->check(CLI::Range(0, 9));
  cmd->add_option("--threads", options->threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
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
                 points_per_side(o), points_per_side(o));
  }
  std::array<ErrorMaps, kConfigs> maps;
  simulate(o, &maps);
  if (progress) std::fprintf(stderr, " maps...");
  // Ten independent jobs: statistics, figure and PNG of each map.
  std::array<Row, kConfigs> rows;
  tbb::parallel_for(std::size_t{0}, 2 * kConfigs, [&](std::size_t job) {
    const std::size_t c = job / 2;
    const bool position = job % 2 == 0;
    const StudyConfiguration& config = kStudyConfigurations[c];
    const ErrorMaps& m = maps[c];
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
    table += summary_row(kStudyConfigurations[c], rows[c], o);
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
