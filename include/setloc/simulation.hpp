// Seeded synthetic scenes with known truth, for tests, benchmarks and the
// Monte Carlo study: three beacons, a sensor moved in straight steps along its
// own xS axis on a plane normal to zS (the motion model of Bouvet & Garcia 2001, §4.1),
// measurements with errors drawn within (or exactly at) the stated bounds.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "setloc/eigen.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"
#include "setloc/se3.hpp"

namespace setloc {

enum class ErrorDraw {
  kUniform,  // uniform within +-bound
  kAtBound,  // exactly +bound or -bound, random sign per angle
  kZero,     // exact measurements
};

struct SimulationOptions {
  double beacon_min_separation = 15.0;  // metres between any two beacons
  double beacon_max_separation = 60.0;
  double beacon_max_height = 6.0;  // beacons at heights in [0, this]
  double sensor_min_height = 1.0;  // above the ground plane z = 0
  double sensor_max_height = 3.0;
  double sensor_max_distance = 60.0;  // from the beacons' centroid (horizontal)
  double max_tilt_deg = 3.0;          // of the rolling plane
  double azimuth_error_arcsec = 100.0;
  double elevation_error_arcsec = 100.0;
  ErrorDraw angle_errors = ErrorDraw::kUniform;
  int stops = 1;
  double step = 1.0;  // true distance of each move
  double odometry_error = 0.01;
  ErrorDraw odometry_errors = ErrorDraw::kUniform;
  double max_turn_deg = 0.0;  // heading change at each stop, uniform +-
  // Each move also drifts by up to this distance in the rolling plane (the
  // model noise alpha of eq. 14: it changes every r_k by at most as much).
  double model_noise = 0.0;
  // The drift anywhere in the ball of radius model_noise, out of the rolling plane too (the
  // meaning of model_noise, docs/cli.md), half of the draws on its surface.
  bool drift_in_space = false;
  bool tracked = true;
  // A near pass when > 0: the sensor starts on a level plane at the height of
  // a random beacon, on a straight line (before drift) that passes this close
  // to the beacon halfway along the stops; the initial range must then hold
  // only the first stop's distances, and later ones may fall below it.
  double pass_distance = 0.0;
  double range_min = 1.0;
  double range_max = 200.0;
  Mounting sensor_in_vehicle;
};

struct SimulatedScene {
  Scene scene;
  std::vector<Pose> world_T_sensor;      // per stop, the truth
  std::vector<Pose> world_T_vehicle;     // per stop
  std::vector<Eigen::Vector3d> r;        // per stop, distances to beacons 1..3
  std::vector<Association> association;  // per stop: m_k of beacon k
};

SimulatedScene simulate_scene(const SimulationOptions& options, std::mt19937_64* rng);

// One stop seen from a known sensor pose: measurement k is of beacon k (the
// identity association), each angle off the truth by an error drawn as `how`
// within +-bound_arcsec, which is also the scene's stated bound; range 1 to 200 m.
Scene simulate_stop(const std::array<Eigen::Vector3d, 3>& beacons, const Pose& world_T_sensor,
                    double bound_arcsec, ErrorDraw how, std::mt19937_64* rng);

// A site of many beacons (docs/locate.md, "Many beacons"): beacons on a square, a sensor that
// sees those within `visibility`, of which it measures some, plus spurious directions.
struct SiteOptions {
  int beacons = 8;
  int measured = 4;          // beacons measured at each stop (at least 3)
  int spurious = 1;          // directions of no beacon at each stop, uniform on the sphere
  int outliers = -1;         // the scene's q; -1: spurious
  double site_size = 200.0;  // metres, square
  double beacon_max_height = 10.0;
  double visibility = 120.0;  // beacons farther are not seen; also the range's upper end
  double bound_arcsec = 20.0;
  ErrorDraw angle_errors = ErrorDraw::kUniform;
  int stops = 1;
  double step = 2.0;
  double odometry_error = 0.01;
  double max_turn_deg = 20.0;
  double model_noise = 0.0;  // each move drifts anywhere in the ball of this radius (docs/cli.md)
  bool tracked = true;       // the same beacons in the same slots at every stop
  // A near pass when > 0: the path, level at a measured beacon's height, passes this close to it
  // halfway; the range's lower end is then 0.1 m and holds at stop 0 only.
  double pass_distance = 0.0;
  // The scene's target_error: each beacon's direction is of a point this far from it (on every
  // other measurement; uniform in the ball of that radius on the others).
  double target_error = 0.0;
  // When >= 3: the first line_beacons beacons stand on one straight line at one height, 8-20 m
  // apart (prisms along a road); the others as above, none on that line.
  int line_beacons = 0;
  // When >= 3 (and line_beacons >= 3): the next second_line_beacons beacons stand on a line
  // parallel to the first, 6-15 m beside it, at a height drawn as the first line's (both sides
  // of a road).
  int second_line_beacons = 0;
  // With a second line: it crosses the first at one of the first line's beacons, which both lines
  // hold (second_line_beacons counts it), level with it and at 40-140 degrees (roads crossing at
  // a prism), instead of running beside it.
  bool crossing_lines = false;
};

struct SimulatedSite {
  Scene scene;
  std::vector<Pose> world_T_sensor;        // per stop
  std::vector<std::vector<int>> matching;  // per stop: the measurement of beacon k, or -1
  std::vector<std::vector<int>> spurious;  // per stop: the spurious measurements
};

SimulatedSite simulate_site(const SiteOptions& options, std::mt19937_64* rng);

// The direction (azimuth, elevation in degrees) of a point in the sensor frame.
Direction direction_of(const Eigen::Vector3d& p_sensor);

}  // namespace setloc
