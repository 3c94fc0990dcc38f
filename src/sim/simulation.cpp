#include "setloc/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "setloc/error.hpp"
#include "setloc/locate/pose.hpp"

namespace setloc {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double draw(ErrorDraw how, double bound, std::mt19937_64* rng) {
  switch (how) {
    case ErrorDraw::kUniform:
      return std::uniform_real_distribution<double>(-bound, bound)(*rng);
    case ErrorDraw::kAtBound:
      return ((*rng)() & 1) ? bound : -bound;
    case ErrorDraw::kZero:
      return 0.0;
  }
  return 0.0;
}

// The direction of a point in the sensor frame, with errors drawn within the bounds.
Direction measure(const Eigen::Vector3d& p_sensor, ErrorDraw how, double azimuth_bound_arcsec,
                  double elevation_bound_arcsec, std::mt19937_64* rng) {
  Direction d = direction_of(p_sensor);
  d.azimuth_deg += draw(how, azimuth_bound_arcsec, rng) / 3600.0;
  d.elevation_deg += draw(how, elevation_bound_arcsec, rng) / 3600.0;
  d.elevation_deg = std::clamp(d.elevation_deg, -90.0, 90.0);
  return d;
}

// Rejection sampling with a bound: options that no draw can meet (a path longer than the range
// allows, as study3d --stops 60 asked for) throw instead of spinning forever. Counting draws takes
// no random numbers, so every draw that succeeds is the one it was.
constexpr int kMaxDraws = 1'000'000;

void count_draw(int* draws, const char* what) {
  if (++*draws > kMaxDraws) {
    throw InvalidInput("simulation", std::string("no draw in ") + std::to_string(kMaxDraws) +
                                         " meets the options: " + what);
  }
}

std::array<Eigen::Vector3d, 3> draw_beacons(const SimulationOptions& o, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int draws = 0;;) {
    count_draw(&draws, "three beacons with these separations");
    std::array<Eigen::Vector3d, 3> b;
    const double reach = o.beacon_max_separation / std::sqrt(3.0);
    for (auto& p : b) {
      const double ang = 2 * std::numbers::pi * u(*rng), rad = reach * std::sqrt(u(*rng));
      p = {rad * std::cos(ang), rad * std::sin(ang), o.beacon_max_height * u(*rng)};
    }
    bool ok = true;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        const double d = (b[i] - b[j]).norm();
        ok = ok && d >= o.beacon_min_separation && d <= o.beacon_max_separation;
      }
    // not nearly collinear: the smallest angle of the triangle above 15 degrees
    for (int i = 0; ok && i < 3; ++i) {
      const Eigen::Vector3d e1 = (b[(i + 1) % 3] - b[i]).normalized(),
                            e2 = (b[(i + 2) % 3] - b[i]).normalized();
      ok = std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) > 15.0 * kDeg;
    }
    if (ok) return b;
  }
}

// A point of the ball of radius r about 0: uniform in direction, half of the time on the
// surface (0.999 r, clear of the rounding of its length).
Eigen::Vector3d ball_drift(double r, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double z = 2.0 * u(*rng) - 1.0, phi = 2.0 * std::numbers::pi * u(*rng);
  const double len = 0.999 * r * (u(*rng) < 0.5 ? 1.0 : std::cbrt(u(*rng)));
  const double c = std::sqrt(std::max(0.0, 1.0 - z * z));
  return len * Eigen::Vector3d(c * std::cos(phi), c * std::sin(phi), z);
}

}  // namespace

Direction direction_of(const Eigen::Vector3d& p) {
  return {std::atan2(p.y(), p.x()) / kDeg, std::atan2(p.z(), std::hypot(p.x(), p.y())) / kDeg};
}

SimulatedScene simulate_scene(const SimulationOptions& o, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SimulatedScene sim;
  Scene& s = sim.scene;
  const auto drawn = draw_beacons(o, rng);
  s.beacons.assign(drawn.begin(), drawn.end());
  s.range_min = o.range_min;
  s.range_max = o.range_max;
  s.azimuth_error_arcsec = o.azimuth_error_arcsec;
  s.elevation_error_arcsec = o.elevation_error_arcsec;
  s.odometry_error = o.odometry_error;
  s.model_noise = o.model_noise;
  s.sensor_in_vehicle = o.sensor_in_vehicle;
  s.tracked = o.tracked;

  // Initial sensor pose: on a tilted rolling plane, zS normal to it.
  const Eigen::Vector3d centroid = (s.beacons[0] + s.beacons[1] + s.beacons[2]) / 3.0;
  Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
  for (int draws = 0; o.pass_distance > 0.0;) {
    count_draw(&draws, "a near pass with every distance in the range");
    const Eigen::Vector3d& near = s.beacons[(*rng)() % 3];
    const double heading = 2 * std::numbers::pi * u(*rng);
    const Eigen::Vector3d along(std::cos(heading), std::sin(heading), 0.0),
        side(-along.y(), along.x(), 0.0);
    // closest approach between the middle stops, on either side of the beacon
    const double before = o.step * (0.5 * (o.stops - 1) + (u(*rng) - 0.5));
    const double offset = ((*rng)() & 1 ? 1.0 : -1.0) * o.pass_distance;
    const Eigen::Vector3d pos = near - before * along + offset * side;
    bool ok = true;
    for (const auto& b : s.beacons) {
      const double d = (b - pos).norm();
      ok = ok && d > o.range_min && d < o.range_max;
    }
    if (!ok) continue;
    world_T_sensor.linear() =
        Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    world_T_sensor.translation() = pos;
    break;
  }
  for (int draws = 0; o.pass_distance <= 0.0;) {
    count_draw(&draws,
               "a start from which every stop's distances stay inside the range (fewer stops, "
               "shorter steps or a wider range)");
    const double ang = 2 * std::numbers::pi * u(*rng),
                 rad = o.sensor_max_distance * std::sqrt(u(*rng));
    const double h = o.sensor_min_height + (o.sensor_max_height - o.sensor_min_height) * u(*rng);
    const Eigen::Vector3d pos(centroid.x() + rad * std::cos(ang),
                              centroid.y() + rad * std::sin(ang), h);
    // Every stop's distances inside the range, with a margin: the moves are
    // straight (turns only change the direction of later moves, so test the
    // reach of o.stops steps in any direction).
    bool ok = true;
    const double reach = (o.stops - 1) * (o.step + o.model_noise);
    for (const auto& b : s.beacons) {
      const double d = (b - pos).norm();
      ok = ok && d - reach > o.range_min + 1.0 && d + reach < o.range_max - 1.0;
    }
    if (!ok) continue;
    const Eigen::Matrix3d tilt = rotation_from_rpy_deg(
        {o.max_tilt_deg * (2 * u(*rng) - 1), o.max_tilt_deg * (2 * u(*rng) - 1), 0.0});
    world_T_sensor.linear() =
        tilt * Eigen::AngleAxisd(2 * std::numbers::pi * u(*rng), Eigen::Vector3d::UnitZ())
                   .toRotationMatrix();
    world_T_sensor.translation() = pos;
    break;
  }

  // Which beacon each measurement slot sees; tracked keeps it across stops.
  std::array<int, 3> beacon_of{0, 1, 2};
  std::shuffle(beacon_of.begin(), beacon_of.end(), *rng);
  const Pose sensor_T_vehicle = vehicle_T_sensor(o.sensor_in_vehicle).inverse();
  for (int stop = 0; stop < o.stops; ++stop) {
    Stop st;
    if (stop > 0) {
      // Straight move along xS, then a turn about zS at the new stop.
      world_T_sensor.translation() += world_T_sensor.linear().col(0) * o.step;
      if (o.model_noise > 0.0) {
        if (o.drift_in_space) {
          world_T_sensor.translation() += ball_drift(o.model_noise, rng);
        } else {  // a disk in the rolling plane
          const double ang = 2 * std::numbers::pi * u(*rng), len = o.model_noise * u(*rng);
          world_T_sensor.translation() += len * (std::cos(ang) * world_T_sensor.linear().col(0) +
                                                 std::sin(ang) * world_T_sensor.linear().col(1));
        }
      }
      st.odometry = std::max(0.0, o.step + draw(o.odometry_errors, o.odometry_error, rng));
      const double turn = o.max_turn_deg * (2 * u(*rng) - 1) * kDeg;
      world_T_sensor.linear() =
          world_T_sensor.linear() *
          Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      if (!o.tracked) std::shuffle(beacon_of.begin(), beacon_of.end(), *rng);
    }
    const Eigen::Isometry3d sensor_T_world = world_T_sensor.inverse();
    Association assoc{};
    Eigen::Vector3d r;
    st.measurements.resize(3);
    for (int m = 0; m < 3; ++m) {
      const int k = beacon_of[m];
      const Eigen::Vector3d p = sensor_T_world * s.beacons[k];
      st.measurements[m] =
          measure(p, o.angle_errors, o.azimuth_error_arcsec, o.elevation_error_arcsec, rng);
      assoc[k] = m;
      r[k] = p.norm();
    }
    s.stops.push_back(st);
    sim.world_T_sensor.push_back(Pose::from_isometry(world_T_sensor));
    sim.world_T_vehicle.push_back(sim.world_T_sensor.back() * sensor_T_vehicle);
    sim.r.push_back(r);
    sim.association.push_back(assoc);
  }
  return sim;
}

Scene simulate_stop(const std::array<Eigen::Vector3d, 3>& beacons, const Pose& world_T_sensor,
                    double bound_arcsec, ErrorDraw how, std::mt19937_64* rng) {
  Scene s;
  s.beacons.assign(beacons.begin(), beacons.end());
  s.azimuth_error_arcsec = bound_arcsec;
  s.elevation_error_arcsec = bound_arcsec;
  Stop st;
  const Pose sensor_T_world = world_T_sensor.inverse();
  st.measurements.resize(3);
  for (int k = 0; k < 3; ++k) {
    st.measurements[k] = measure(sensor_T_world * beacons[k], how, bound_arcsec, bound_arcsec, rng);
  }
  s.stops.push_back(st);
  return s;
}

SimulatedSite simulate_site(const SiteOptions& o, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int q = o.outliers >= 0 ? o.outliers : o.spurious;
  const double reach = (o.stops - 1) * (o.step + o.model_noise);
  for (int draws = 0;;) {
    count_draw(&draws, "a site where the sensor sees enough beacons at every stop");
    SimulatedSite sim;
    Scene& s = sim.scene;
    // A line of beacons first, then beacons at least 2 m apart, every triangle with a beacon
    // drawn here at least 1 m^2.
    if (o.line_beacons >= 3) {
      const double heading = 2 * std::numbers::pi * u(*rng);
      const Eigen::Vector3d along(std::cos(heading), std::sin(heading), 0.0);
      Eigen::Vector3d b(o.site_size * u(*rng), o.site_size * u(*rng),
                        o.beacon_max_height * u(*rng));
      const Eigen::Vector3d start = b;
      for (int k = 0; k < o.line_beacons && k < o.beacons; ++k) {
        s.beacons.push_back(b);
        b += (8.0 + 12.0 * u(*rng)) * along;
      }
      if (o.second_line_beacons >= 3 && o.crossing_lines) {
        const int first = static_cast<int>(s.beacons.size());
        const Eigen::Vector3d cross = s.beacons[(*rng)() % first];
        const double turn = heading + std::numbers::pi * (40.0 + 100.0 * u(*rng)) / 180.0;
        const Eigen::Vector3d across(std::cos(turn), std::sin(turn), 0.0);
        // Offsets along the second line, the crossing at the `at`-th of them.
        const int at = static_cast<int>((*rng)() % o.second_line_beacons);
        std::vector<double> offset = {0.0};
        for (int k = 1; k < o.second_line_beacons; ++k)
          offset.push_back(offset.back() + 8.0 + 12.0 * u(*rng));
        for (int k = 0; k < o.second_line_beacons && static_cast<int>(s.beacons.size()) < o.beacons;
             ++k)
          if (k != at) s.beacons.push_back(cross + (offset[k] - offset[at]) * across);
      } else if (o.second_line_beacons >= 3) {
        const Eigen::Vector3d beside(-along.y(), along.x(), 0.0);
        Eigen::Vector3d c = start + (6.0 + 9.0 * u(*rng)) * beside + 10.0 * u(*rng) * along;
        c.z() = o.beacon_max_height * u(*rng);
        for (int k = 0; k < o.second_line_beacons && static_cast<int>(s.beacons.size()) < o.beacons;
             ++k) {
          s.beacons.push_back(c);
          c += (8.0 + 12.0 * u(*rng)) * along;
        }
      }
    }
    for (int beacon_draws = 0; static_cast<int>(s.beacons.size()) < o.beacons;) {
      count_draw(&beacon_draws, "beacons 2 m apart on the site");
      const Eigen::Vector3d b(o.site_size * u(*rng), o.site_size * u(*rng),
                              o.beacon_max_height * u(*rng));
      bool ok = true;
      for (std::size_t i = 0; i < s.beacons.size() && ok; ++i) {
        ok = (b - s.beacons[i]).norm() >= 2.0;
        for (std::size_t j = i + 1; j < s.beacons.size() && ok; ++j)
          ok = 0.5 * (s.beacons[i] - b).cross(s.beacons[j] - b).norm() >= 1.0;
      }
      if (ok) s.beacons.push_back(b);
    }
    s.range_min = o.pass_distance > 0.0 ? 0.1 : 1.0;
    s.range_max = o.visibility;
    s.azimuth_error_arcsec = s.elevation_error_arcsec = o.bound_arcsec;
    s.odometry_error = o.odometry_error;
    s.model_noise = o.model_noise;
    s.outliers = q;
    s.tracked = o.tracked;
    s.target_error = o.target_error;
    // The sensor: level within 3 degrees (none on a near pass), at 1-3 m (a beacon's height on a
    // near pass), where it sees enough beacons at every stop.
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    bool placed = false;
    for (int attempt = 0; attempt < 200 && !placed; ++attempt) {
      const double heading = 2 * std::numbers::pi * u(*rng);
      Eigen::Vector3d pos;
      Eigen::Matrix3d tilt = Eigen::Matrix3d::Identity();
      if (o.pass_distance > 0.0) {
        const Eigen::Vector3d& near = s.beacons[(*rng)() % s.beacons.size()];
        const Eigen::Vector3d along(std::cos(heading), std::sin(heading), 0.0),
            side(-along.y(), along.x(), 0.0);
        const double before = o.step * (0.5 * (o.stops - 1) + (u(*rng) - 0.5));
        pos = near - before * along + ((*rng)() & 1 ? 1.0 : -1.0) * o.pass_distance * side;
      } else {
        pos = Eigen::Vector3d(o.site_size * u(*rng), o.site_size * u(*rng), 1.0 + 2.0 * u(*rng));
        tilt = rotation_from_rpy_deg({3.0 * (2 * u(*rng) - 1), 3.0 * (2 * u(*rng) - 1), 0.0});
      }
      // Beacons seen from everywhere along the path (within visibility - reach of the start),
      // and at stop 0 within the range.
      int seen = 0;
      for (const auto& b : s.beacons) {
        const double d = (b - pos).norm();
        if (d + reach < o.visibility && d > s.range_min + (o.pass_distance > 0.0 ? 0.0 : reach))
          ++seen;
      }
      if (seen < o.measured) continue;
      pose.linear() =
          tilt * Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      pose.translation() = pos;
      placed = true;
    }
    if (!placed) continue;
    std::vector<int> visible;
    for (int k = 0; k < o.beacons; ++k) {
      const double d = (s.beacons[k] - pose.translation()).norm();
      if (d + reach < o.visibility && d > s.range_min + (o.pass_distance > 0.0 ? 0.0 : reach))
        visible.push_back(k);
    }
    // The slots: measured beacons and spurious ones; tracked keeps them at every stop.
    const int m = o.measured + o.spurious;
    std::vector<int> slot(static_cast<std::size_t>(m), -1);  // beacon of each slot, -1 spurious
    auto draw_slots = [&] {
      std::shuffle(visible.begin(), visible.end(), *rng);
      for (int i = 0; i < m; ++i) slot[i] = i < o.measured ? visible[i] : -1;
      std::shuffle(slot.begin(), slot.end(), *rng);
    };
    draw_slots();
    for (int stop = 0; stop < o.stops; ++stop) {
      Stop st;
      if (stop > 0) {
        pose.translation() += pose.linear().col(0) * o.step;
        if (o.model_noise > 0.0) pose.translation() += ball_drift(o.model_noise, rng);
        st.odometry =
            std::max(0.0, o.step + draw(ErrorDraw::kUniform, 0.999 * o.odometry_error, rng));
        if (o.pass_distance <= 0.0) {
          const double turn = o.max_turn_deg * (2 * u(*rng) - 1) * kDeg;
          pose.linear() =
              pose.linear() * Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        }
        if (!o.tracked) draw_slots();
      }
      const Pose world_T_sensor(pose.linear(), pose.translation());
      const Pose sensor_T_world = world_T_sensor.inverse();
      std::vector<int> matching(static_cast<std::size_t>(o.beacons), -1), spurious;
      std::vector<Eigen::Vector3d> beacon_dirs;
      for (const auto& b : s.beacons) beacon_dirs.push_back((sensor_T_world * b).normalized());
      for (int i = 0; i < m; ++i) {
        if (slot[i] >= 0) {
          Eigen::Vector3d sighted = s.beacons[slot[i]];
          if (o.target_error > 0.0) {
            const Eigen::Vector3d off = ball_drift(o.target_error, rng);
            sighted += i % 2 ? off : 0.999 * o.target_error * off.normalized();
          }
          st.measurements.push_back(measure(sensor_T_world * sighted, o.angle_errors,
                                            0.999 * o.bound_arcsec, 0.999 * o.bound_arcsec, rng));
          matching[slot[i]] = i;
        } else {
          // Uniform on the sphere, at least half a degree from every beacon's direction.
          Eigen::Vector3d v;
          for (bool far = false; !far;) {
            const double z = 2 * u(*rng) - 1, phi = 2 * std::numbers::pi * u(*rng);
            v = Eigen::Vector3d(std::sqrt(1 - z * z) * std::cos(phi),
                                std::sqrt(1 - z * z) * std::sin(phi), z);
            far = true;
            for (const auto& w : beacon_dirs) far = far && v.dot(w) < std::cos(0.5 * kDeg);
          }
          st.measurements.push_back(direction_of(v));
          spurious.push_back(i);
        }
      }
      s.stops.push_back(std::move(st));
      sim.world_T_sensor.push_back(world_T_sensor);
      sim.matching.push_back(std::move(matching));
      sim.spurious.push_back(std::move(spurious));
    }
    return sim;
  }
}

}  // namespace setloc
