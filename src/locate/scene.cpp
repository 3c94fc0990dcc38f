#include "setloc/scene.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "setloc/error.hpp"
#include "setloc/interval.hpp"
#include "setloc/measurement.hpp"

namespace setloc {
namespace {

// Lengths beyond this (a million kilometres) are not a vehicle's; they would
// also overflow the squares the equations are made of.
constexpr double kMaxLength = 1e9;

void require_finite(double v, const std::string& where) {
  if (!std::isfinite(v)) throw InvalidInput(where, "must be a finite number");
}

void require_length(double v, const std::string& where) {
  require_finite(v, where);
  if (std::fabs(v) > kMaxLength) throw InvalidInput(where, "magnitude above 1e9 (metres)");
}

// v as it would be read back: the shortest decimal that gives the same double (-1e-09, not
// -0.000000).
std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// what: the quantity's name in the message ("a bound on |error|", "a standard deviation").
void require_non_negative(double v, const std::string& where,
                          const char* what = "a bound on |error|") {
  require_finite(v, where);
  if (v < 0.0)
    throw InvalidInput(where, std::string("must be >= 0 (") + what + "), got " + shortest(v));
}

}  // namespace

BeaconLines::BeaconLines(const std::vector<Eigen::Vector3d>& beacons) : n_(beacons.size()) {
  double scale = 0.0;
  for (std::size_t i = 0; i < n_; ++i)
    for (std::size_t j = i + 1; j < n_; ++j)
      scale = std::fmax(scale, (beacons[i] - beacons[j]).norm());
  // Each unordered triple is decided once, from its lowest index, and the table holds that one
  // answer in all six orders: computed from another corner the area rounds otherwise, and two
  // answers for one triple broke the bound below (a thin parallelogram of four beacons whose
  // every triple the table called collinear, with no line of four).
  collinear_.assign(n_ * n_ * n_, 0);
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t j = i + 1; j < n_; ++j) {
      for (std::size_t k = j + 1; k < n_; ++k) {
        const double area = (beacons[j] - beacons[i]).cross(beacons[k] - beacons[i]).norm();
        if (!(area <= 1e-9 * scale * scale)) continue;
        const std::size_t t[3] = {i, j, k};
        for (const auto& [a, b, c] :
             {std::array{0, 1, 2}, std::array{0, 2, 1}, std::array{1, 0, 2}, std::array{1, 2, 0},
              std::array{2, 0, 1}, std::array{2, 1, 0}})
          collinear_[(t[a] * n_ + t[b]) * n_ + t[c]] = 1;
      }
    }
  }
  // The line of beacons i and j: they and every beacon the table puts on a line with both. A set
  // whose every triple the table calls collinear lies within the line of any two of its members,
  // so no such set holds more beacons than the longest of these lines.
  for (std::size_t i = 0; i < n_; ++i) {
    for (std::size_t j = i + 1; j < n_; ++j) {
      std::vector<int> line = {static_cast<int>(i), static_cast<int>(j)};
      for (std::size_t k = 0; k < n_; ++k)
        if (k != i && k != j &&
            collinear(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)))
          line.push_back(static_cast<int>(k));
      if (line.size() > longest_line_.size()) {
        std::sort(line.begin(), line.end());
        longest_line_ = std::move(line);
      }
    }
  }
  find_layout();
}

void BeaconLines::find_layout() {
  const int n = static_cast<int>(n_);
  // Apart: beacons joined by a collinear triple, transitively; then each group's every triple
  // collinear.
  std::vector<int> root(n_);
  for (int i = 0; i < n; ++i) root[i] = i;
  const auto find = [&](int i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  const auto join = [&](int a, int b) {
    a = find(a), b = find(b);
    if (a != b) root[std::max(a, b)] = std::min(a, b);
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k)
        if (collinear(i, j, k)) join(i, j), join(i, k);
  bool apart = true;
  for (int i = 0; i < n && apart; ++i)
    for (int j = i + 1; j < n && apart; ++j)
      for (int k = j + 1; k < n && apart; ++k)
        apart = !(find(i) == find(j) && find(j) == find(k) && !collinear(i, j, k));
  layout_ = apart ? Layout::kApart : Layout::kCrossing;
  // Crossing: for every collinear triple i, j, k, the lines of (i, j), (i, k) and (j, k) are one:
  // every other beacon is collinear with all three pairs or with none. Every triple of that line
  // is then collinear too: for x, y on it besides i and j, (i, j, x) collinear makes the line of
  // (i, x) that of (i, j), which holds y; so (i, x, y) is collinear, the line of (x, y) is that
  // of (i, x), and it holds every other member.
  if (!apart) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        for (int k = j + 1; k < n; ++k) {
          if (!collinear(i, j, k)) continue;
          for (int x = 0; x < n; ++x) {
            if (x == i || x == j || x == k) continue;
            const bool ij = collinear(i, j, x);
            if (collinear(i, k, x) != ij || collinear(j, k, x) != ij) {
              layout_ = Layout::kTangled;
              return;
            }
          }
        }
  }
  // Each line once, from its first two beacons (apart, a group is the line of any two of it).
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      std::vector<int> line = {i, j};
      bool first_two = true;
      for (int x = 0; x < n && first_two; ++x) {
        if (x == i || x == j || !collinear(i, j, x)) continue;
        first_two = x > j;
        line.push_back(x);
      }
      if (first_two && line.size() >= 3) lines_.push_back(std::move(line));
    }
}

Direction measured_direction(const Reading& reading, const AngleConventions& conventions) {
  const ReadingBox box = reading_box(reading, conventions);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  Direction d;
  d.azimuth_deg = std::remainder(box.azimuth.mid() * kDeg, 360.0);
  d.elevation_deg = std::fmax(-90.0, std::fmin(90.0, box.elevation.mid() * kDeg));
  d.reading = reading;
  return d;
}

bool Scene::is_three_beacon() const {
  if (beacons.size() != 3 || outliers != 0) return false;
  for (const Stop& s : stops)
    if (s.measurements.size() != 3) return false;
  return true;
}

std::array<Eigen::Vector3d, 3> beacon_triple(const Scene& scene, const std::array<int, 3>& k) {
  return {scene.beacons.at(k[0]), scene.beacons.at(k[1]), scene.beacons.at(k[2])};
}

void validate(const Scene& scene) {
  const int n = static_cast<int>(scene.beacons.size());
  if (n < 3) {
    throw InvalidInput("beacons", "at least 3 beacons are needed, got " + std::to_string(n));
  }
  if (n > kMaxBeacons) {
    throw InvalidInput("beacons", std::to_string(n) + " beacons: at most " +
                                      std::to_string(kMaxBeacons) + " are supported");
  }
  double scale = 0.0;
  for (int k = 0; k < n; ++k) {
    for (int c = 0; c < 3; ++c) {
      require_length(scene.beacons[k][c],
                     "beacons[" + std::to_string(k) + "][" + std::to_string(c) + "]");
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j)
      scale = std::fmax(scale, (scene.beacons[i] - scene.beacons[j]).norm());
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if ((scene.beacons[i] - scene.beacons[j]).norm() <= 1e-9 * scale || scale == 0.0) {
        throw InvalidInput(
            "beacons[" + std::to_string(j) + "]",
            "beacons " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
      }
    }
  }
  // The distance equations need d^2 > 0 in interval arithmetic (no interior
  // critical point of g), with each coordinate the decimal it was written as.
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      Interval d2(0.0);
      for (int c = 0; c < 3; ++c)
        d2 += sqr(decimal(scene.beacons[i][c]) - decimal(scene.beacons[j][c]));
      if (!(d2.lo() > 0.0)) {
        throw InvalidInput("beacons[" + std::to_string(j) + "]",
                           "beacons " + std::to_string(i) + " and " + std::to_string(j) +
                               " are closer than double precision resolves");
      }
    }
  }
  // Some three beacons span a plane: the beacon frame of a base (enclosure.hpp) needs it. With
  // three beacons, or all on one line, no pose is isolated.
  const BeaconLines lines(scene.beacons);
  const std::vector<int>& l = lines.longest_line();
  const auto line_names = [&l] {  // "0, 1, 2 and 3", for the messages
    std::string names;
    for (std::size_t i = 0; i < l.size(); ++i)
      names += (i == 0 ? "" : i + 1 == l.size() ? " and " : ", ") + std::to_string(l[i]);
    return names;
  };
  if (lines.longest() == n) {
    throw InvalidInput("beacons", "beacons " + std::to_string(l[0]) + ", " + std::to_string(l[1]) +
                                      " and " + std::to_string(l[2]) +
                                      " are collinear, as are all " + std::to_string(n) +
                                      " beacons: three must span a plane (the beacon frame of a "
                                      "base)");
  }
  if (scene.outliers < 0) {
    throw InvalidInput("outliers",
                       "must be >= 0 (at most q measurements of a stop are "
                       "spurious), got " +
                           std::to_string(scene.outliers));
  }
  if (const int line = lines.longest();
      line >= 3 && lines.measurements_needed(scene.outliers) > kMaxMeasurements) {
    throw InvalidInput("beacons",
                       "beacons " + line_names() + " lie on one line: a stop would need q + " +
                           std::to_string(line) +
                           " + 1 = " + std::to_string(lines.measurements_needed(scene.outliers)) +
                           " measurements at every stop, more than the " +
                           std::to_string(kMaxMeasurements) + " supported");
  }
  require_length(scene.range_min, "range[0]");
  require_length(scene.range_max, "range[1]");
  if (scene.range_min <= 0.0) throw InvalidInput("range[0]", "must be > 0 (a distance)");
  if (!(scene.range_min < scene.range_max)) {
    throw InvalidInput("range", "must be [min, max] with min < max");
  }
  // Checked also where angle_error_arcsec gives the bounds: a bad value is refused wherever it is.
  require_finite(scene.bound_sigmas, "bound_sigmas");
  if (!(scene.bound_sigmas > 0.0)) throw InvalidInput("bound_sigmas", "must be > 0");
  if (scene.angle_sigma) {
    require_non_negative(scene.angle_sigma->hz, "angle_sigma.hz", "a standard deviation");
    require_non_negative(scene.angle_sigma->v, "angle_sigma.v", "a standard deviation");
    const Interval k = Interval(scene.bound_sigmas) * sigma_unit_to_rad(scene.angle_sigma->unit);
    if ((Interval(scene.angle_sigma->hz) * k).hi() >= pi().lo()) {
      throw InvalidInput("angle_sigma.hz",
                         "a bound (bound_sigmas * sigma) of half a turn or more carries no "
                         "information");
    }
    if ((Interval(scene.angle_sigma->v) * k).hi() >= half_pi().lo()) {
      throw InvalidInput("angle_sigma.v",
                         "a bound (bound_sigmas * sigma) of a quarter turn or more carries no "
                         "information");
    }
  } else {
    require_non_negative(scene.azimuth_error_arcsec, "angle_error_arcsec.azimuth");
    require_non_negative(scene.elevation_error_arcsec, "angle_error_arcsec.elevation");
    if (scene.azimuth_error_arcsec >= 180.0 * 3600.0) {
      throw InvalidInput("angle_error_arcsec.azimuth",
                         "a bound of half a turn (648000) or more carries no information");
    }
    if (scene.elevation_error_arcsec >= 90.0 * 3600.0) {
      throw InvalidInput("angle_error_arcsec.elevation",
                         "a bound of a quarter turn (324000) or more carries no information");
    }
  }
  try {
    angle_to_rad(scene.angles.hz_zero, scene.angles.unit);
  } catch (const InvalidInput& e) {
    throw InvalidInput("angles.hz_zero", std::string(e.what()).substr(e.where().size() + 2));
  }
  require_non_negative(scene.target_error, "target_error");
  require_length(scene.target_error, "target_error");
  if (!scene.beacon_error.empty() && scene.beacon_error.size() != scene.beacons.size()) {
    throw InvalidInput("beacon_error", "expected " + std::to_string(n) +
                                           " numbers (one per beacon) or none, got " +
                                           std::to_string(scene.beacon_error.size()));
  }
  for (std::size_t k = 0; k < scene.beacon_error.size(); ++k) {
    require_non_negative(scene.beacon_error[k], "beacon_error[" + std::to_string(k) + "]");
    require_length(scene.beacon_error[k], "beacon_error[" + std::to_string(k) + "]");
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double ei = scene.beacon_error_at(i), ej = scene.beacon_error_at(j);
      if (ei == 0.0 && ej == 0.0) continue;
      Interval d2(0.0);
      for (int c = 0; c < 3; ++c) {
        d2 += sqr(decimal(scene.beacons[i][c]) - decimal(scene.beacons[j][c]) + decimal_bound(ei) -
                  decimal_bound(ej));
      }
      if (!(d2.lo() > 0.0)) {
        throw InvalidInput("beacon_error",
                           "beacons " + std::to_string(i) + " and " + std::to_string(j) +
                               " may coincide within their bounds; the distance equations "
                               "need them apart");
      }
    }
  }
  require_non_negative(scene.odometry_error, "odometry_error");
  require_length(scene.odometry_error, "odometry_error");
  require_non_negative(scene.model_noise, "model_noise");
  require_length(scene.model_noise, "model_noise");
  for (int c = 0; c < 3; ++c) {
    require_length(scene.sensor_in_vehicle.translation[c],
                   "sensor_in_vehicle.translation[" + std::to_string(c) + "]");
    require_finite(scene.sensor_in_vehicle.rpy_deg[c],
                   "sensor_in_vehicle.rpy_deg[" + std::to_string(c) + "]");
  }
  if (scene.stops.empty()) throw InvalidInput("stops", "at least one stop is needed");
  for (std::size_t s = 0; s < scene.stops.size(); ++s) {
    const std::string where = "stops[" + std::to_string(s) + "]";
    const Stop& stop = scene.stops[s];
    if (s == 0 && stop.odometry) {
      throw InvalidInput(where + ".odometry", "the first stop has no travelled distance");
    }
    if (s > 0) {
      if (!stop.odometry)
        throw InvalidInput(where + ".odometry", "missing (distance from the previous stop)");
      require_length(*stop.odometry, where + ".odometry");
      if (*stop.odometry < 0.0) {
        throw InvalidInput(
            where + ".odometry",
            "must be >= 0: the distance travelled along the previous sensor axis xS");
      }
    }
    const int m_count = static_cast<int>(stop.measurements.size());
    if (m_count < 3) {
      throw InvalidInput(where + ".measurements",
                         "at least 3 measurements are needed, got " + std::to_string(m_count));
    }
    if (m_count > kMaxMeasurements) {
      throw InvalidInput(where + ".measurements",
                         std::to_string(m_count) + " measurements: at most " +
                             std::to_string(kMaxMeasurements) + " per stop are supported");
    }
    if (scene.outliers > m_count - 3) {
      throw InvalidInput("outliers", "q = " + std::to_string(scene.outliers) + " but " + where +
                                         " has " + std::to_string(m_count) +
                                         " measurements: q must be at most M - 3 (three "
                                         "directions of beacons are needed at every stop)");
    }
    // Beacons on one line are no base (BeaconLines): a stop's measurements must leave more of
    // them matched than any line holds, else they may all be of the line's beacons, whose poses
    // form a circle about it and are not enclosed (docs/locate.md, "Many beacons").
    if (const int line = lines.longest();
        line >= 3 && m_count < lines.measurements_needed(scene.outliers)) {
      throw InvalidInput(where + ".measurements",
                         std::to_string(m_count) +
                             " measurements, of which up to q = " + std::to_string(scene.outliers) +
                             " spurious, may all be of beacons " + line_names() +
                             ", which lie on one line: their poses are a circle about it, not a "
                             "point; a stop of this site needs at least q + " +
                             std::to_string(line) +
                             " + 1 = " + std::to_string(lines.measurements_needed(scene.outliers)) +
                             " measurements");
    }
    for (int m = 0; m < m_count; ++m) {
      const std::string mw = where + ".measurements[" + std::to_string(m) + "]";
      if (const auto& r = stop.measurements[m].reading) {
        try {
          reading_box(*r, scene.angles);
        } catch (const InvalidInput& e) {
          throw InvalidInput(mw + "." + e.where(),
                             std::string(e.what()).substr(e.where().size() + 2));
        }
      }
      require_angle_reading(stop.measurements[m].azimuth_deg, mw + ".azimuth_deg");
      require_finite(stop.measurements[m].elevation_deg, mw + ".elevation_deg");
      // A measured elevation may pass +-90 by up to its bound (a beacon near the zenith); the
      // direction box clips it to [-90, 90], where every true elevation lies. Beyond the bound no
      // elevation is within it of the measurement: refused, as the box would be empty.
      const double e = stop.measurements[m].elevation_deg;
      if (std::fabs(e) > 90.0 && !stop.measurements[m].reading) {
        const Interval widened = deg_to_rad(decimal(e)) + angle_bounds(scene).elevation;
        if (!widened.intersects(Interval(-half_pi().hi(), half_pi().hi()))) {
          throw InvalidInput(mw + ".elevation_deg",
                             "must be within [-90, 90], or beyond it by at most the elevation "
                             "bound (the measurement of a beacon near the zenith or nadir)");
        }
      }
    }
  }
}

}  // namespace setloc
