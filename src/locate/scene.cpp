#include "setloc/scene.hpp"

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

void require_non_negative(double v, const std::string& where) {
  require_finite(v, where);
  if (v < 0.0)
    throw InvalidInput(where, "must be >= 0 (a bound on |error|), got " + std::to_string(v));
}

}  // namespace

Direction measured_direction(const Reading& reading, const AngleConventions& conventions) {
  const ReadingBox box = reading_box(reading, conventions);
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  Direction d;
  d.azimuth_deg = std::remainder(box.azimuth.mid() * kDeg, 360.0);
  d.elevation_deg = std::fmax(-90.0, std::fmin(90.0, box.elevation.mid() * kDeg));
  d.reading = reading;
  return d;
}

void validate(const Scene& scene) {
  double scale = 0.0;
  for (int k = 0; k < 3; ++k) {
    for (int c = 0; c < 3; ++c) {
      require_length(scene.beacons[k][c],
                     "beacons[" + std::to_string(k) + "][" + std::to_string(c) + "]");
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j)
      scale = std::fmax(scale, (scene.beacons[i] - scene.beacons[j]).norm());
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      if ((scene.beacons[i] - scene.beacons[j]).norm() <= 1e-9 * scale || scale == 0.0) {
        throw InvalidInput(
            "beacons", "beacons " + std::to_string(i) + " and " + std::to_string(j) + " coincide");
      }
    }
  }
  // The distance equations need d^2 > 0 in interval arithmetic (no interior
  // critical point of g), with each coordinate the decimal it was written as.
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      Interval d2(0.0);
      for (int c = 0; c < 3; ++c)
        d2 += sqr(decimal(scene.beacons[i][c]) - decimal(scene.beacons[j][c]));
      if (!(d2.lo() > 0.0)) {
        throw InvalidInput("beacons", "beacons " + std::to_string(i) + " and " + std::to_string(j) +
                                          " are closer than double precision resolves");
      }
    }
  }
  const Eigen::Vector3d n =
      (scene.beacons[1] - scene.beacons[0]).cross(scene.beacons[2] - scene.beacons[0]);
  if (n.norm() <= 1e-9 * scale * scale) {
    throw InvalidInput("beacons",
                       "the three beacons are collinear; the beacon frame needs three "
                       "non-aligned beacons");
  }
  require_length(scene.range_min, "range[0]");
  require_length(scene.range_max, "range[1]");
  if (scene.range_min <= 0.0) throw InvalidInput("range[0]", "must be > 0 (a distance)");
  if (!(scene.range_min < scene.range_max)) {
    throw InvalidInput("range", "must be [min, max] with min < max");
  }
  if (scene.angle_sigma) {
    require_non_negative(scene.angle_sigma->hz, "angle_sigma.hz");
    require_non_negative(scene.angle_sigma->v, "angle_sigma.v");
    require_finite(scene.bound_sigmas, "bound_sigmas");
    if (!(scene.bound_sigmas > 0.0)) throw InvalidInput("bound_sigmas", "must be > 0");
    const Interval k = Interval(scene.bound_sigmas) * sigma_unit_to_rad(scene.angle_sigma->unit);
    if ((Interval(scene.angle_sigma->hz) * k).hi() >= pi().lo() ||
        (Interval(scene.angle_sigma->v) * k).hi() >= half_pi().lo()) {
      throw InvalidInput(
          "angle_sigma",
          "bounds (bound_sigmas * sigma) of half a turn or more carry no information");
    }
  } else {
    require_non_negative(scene.azimuth_error_arcsec, "angle_error_arcsec.azimuth");
    require_non_negative(scene.elevation_error_arcsec, "angle_error_arcsec.elevation");
    if (scene.azimuth_error_arcsec >= 180.0 * 3600.0 ||
        scene.elevation_error_arcsec >= 90.0 * 3600.0) {
      throw InvalidInput("angle_error_arcsec",
                         "bounds of half a turn or more carry no information");
    }
  }
  try {
    angle_to_rad(scene.angles.hz_zero, scene.angles.unit);
  } catch (const InvalidInput& e) {
    throw InvalidInput("angles.hz_zero", std::string(e.what()).substr(e.where().size() + 2));
  }
  require_non_negative(scene.target_error, "target_error");
  require_length(scene.target_error, "target_error");
  for (int k = 0; k < 3; ++k) {
    require_non_negative(scene.beacon_error[k], "beacon_error[" + std::to_string(k) + "]");
    require_length(scene.beacon_error[k], "beacon_error[" + std::to_string(k) + "]");
  }
  if (scene.beacon_error != std::array<double, 3>{}) {
    for (const Interval& d2 : squared_beacon_distances(scene)) {
      if (!(d2.lo() > 0.0)) {
        throw InvalidInput("beacon_error",
                           "two beacons may coincide within their bounds; the distance equations "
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
    for (int m = 0; m < 3; ++m) {
      const std::string mw = where + ".measurements[" + std::to_string(m) + "]";
      if (const auto& r = stop.measurements[m].reading) {
        try {
          reading_box(*r, scene.angles);
        } catch (const InvalidInput& e) {
          throw InvalidInput(mw + "." + e.where(),
                             std::string(e.what()).substr(e.where().size() + 2));
        }
      }
      require_finite(stop.measurements[m].azimuth_deg, mw + ".azimuth_deg");
      require_finite(stop.measurements[m].elevation_deg, mw + ".elevation_deg");
      if (std::fabs(stop.measurements[m].elevation_deg) > 90.0) {
        throw InvalidInput(mw + ".elevation_deg", "must be within [-90, 90]");
      }
    }
  }
}

}  // namespace setloc
