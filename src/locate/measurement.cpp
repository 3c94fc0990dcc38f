#include "setloc/measurement.hpp"

#include <cmath>

namespace setloc {

DirectionBox direction_box(const Direction& d, double azimuth_error_arcsec,
                           double elevation_error_arcsec) {
  // Every number is the decimal it was written as (interval.hpp, decimal).
  return direction_box(d, AngleConventions{},
                       {arcsec_to_rad(decimal_bound(azimuth_error_arcsec)),
                        arcsec_to_rad(decimal_bound(elevation_error_arcsec))});
}

AngleBounds angle_bounds(const Scene& scene) {
  if (!scene.angle_sigma) {
    return {arcsec_to_rad(decimal_bound(scene.azimuth_error_arcsec)),
            arcsec_to_rad(decimal_bound(scene.elevation_error_arcsec))};
  }
  const AngleSigma& s = *scene.angle_sigma;
  const Interval k = decimal(scene.bound_sigmas) * sigma_unit_to_rad(s.unit);
  return {decimal_bound(s.hz) * k, decimal_bound(s.v) * k};
}

DirectionBox direction_box(const Direction& d, const AngleConventions& conventions,
                           const AngleBounds& bounds) {
  const Interval clip(-half_pi().hi(), half_pi().hi());
  if (d.reading) {
    const ReadingBox r = reading_box(*d.reading, conventions);
    return {r.azimuth + bounds.azimuth, intersect(r.elevation + bounds.elevation, clip)};
  }
  // Reducing the degrees first keeps huge azimuths meaningful.
  return {deg_to_rad(decimal_mod(d.azimuth_deg, 360.0)) + bounds.azimuth,
          intersect(deg_to_rad(decimal(d.elevation_deg)) + bounds.elevation, clip)};
}

IVector3 unit_vector(const DirectionBox& d) {
  const Interval ce = cos(d.elevation);
  return {ce * cos(d.azimuth), ce * sin(d.azimuth), sin(d.elevation)};
}

Interval two_cos_between(const DirectionBox& a, const DirectionBox& b) {
  // cos t = cos(s_a - s_b) - 2 cos s_a cos s_b sin^2(dl / 2): exact identity
  // of eq. 5; the azimuths enter only through their difference.
  const Interval half_dl = (a.azimuth - b.azimuth) * Interval(0.5);
  const Interval c = cos(a.elevation - b.elevation) -
                     Interval(2.0) * cos(a.elevation) * cos(b.elevation) * sqr(sin(half_dl));
  return intersect(Interval(2.0) * c, Interval(-2.0, 2.0));
}

StopIntervals stop_intervals(const Stop& stop, const Scene& scene) {
  StopIntervals s;
  const AngleBounds bounds = angle_bounds(scene);
  for (int m = 0; m < 3; ++m)
    s.directions[m] = direction_box(stop.measurements[m], scene.angles, bounds);
  for (int m = 0; m < 3; ++m) {
    for (int n = m + 1; n < 3; ++n) {
      s.a(m, n) = s.a(n, m) = two_cos_between(s.directions[m], s.directions[n]);
    }
    s.a(m, m) = Interval(2.0);
  }
  return s;
}

IVector3 squared_beacon_distances(const Scene& scene) {
  IVector3 d2;
  for (int p = 0; p < 3; ++p) {
    const auto& bi = scene.beacons[kBeaconPairs[p][0]];
    const auto& bj = scene.beacons[kBeaconPairs[p][1]];
    // With beacon_error each coordinate lies in decimal(b) + [-e, e]; every coordinate appears
    // once in the sum of squares, so its interval evaluation is the range over the boxes.
    const double ei = scene.beacon_error_at(kBeaconPairs[p][0]);
    const double ej = scene.beacon_error_at(kBeaconPairs[p][1]);
    Interval s(0.0);
    for (int c = 0; c < 3; ++c) {
      Interval diff = decimal(bi[c]) - decimal(bj[c]);
      if (ei != 0.0 || ej != 0.0) diff = diff + decimal_bound(ei) - decimal_bound(ej);
      s += sqr(diff);
    }
    d2[p] = s;
  }
  return d2;
}

}  // namespace setloc
