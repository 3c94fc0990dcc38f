// A recorded localization problem: three beacons in the world frame F0, the
// theodolite's bounded errors, and a sequence of stops, each with the three
// (unlabelled) beacon directions measured in the sensor frame FS:
// azimuth = atan2(yS, xS), elevation = atan(zS / hypot(xS, yS)) (Bouvet & Garcia 2001, eq. 1).
// Angles are kept in the units they were recorded in (degrees, arc seconds)
// so that the conversion to radians is done once, with outward rounding.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "setloc/angles.hpp"
#include "setloc/eigen.hpp"

namespace setloc {

struct Direction {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  // When set, the instrument's reading in the scene's AngleConventions: it is
  // what the enclosures are computed from, and the degrees above are only its
  // approximate value (for starting points, pictures and summaries).
  std::optional<Reading> reading = std::nullopt;
};

struct Stop {
  // Distance travelled from the previous stop along its sensor axis xS, on a
  // plane to which zS is normal; absent at the first stop.
  std::optional<double> odometry;
  // M >= 3 directions, in the instrument's order; with Scene::outliers = q, up to q of them may be
  // of no beacon.
  std::vector<Direction> measurements;
};

struct Mounting {  // vehicle_T_sensor (M_T_S): x_vehicle = R x_sensor + t
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();  // R = Rz(yaw) Ry(pitch) Rx(roll)
};

// Limits of a scene (validate()): the combinatorics grow with them (docs/locate.md).
inline constexpr int kMaxBeacons = 64;
inline constexpr int kMaxMeasurements = 16;

struct Scene {
  std::vector<Eigen::Vector3d> beacons;  // N >= 3, world frame F0
  // q: at most this many measurements of each stop are of no beacon (spurious).
  int outliers = 0;
  double range_min = 1.0;  // initial box [range_min, range_max] for every r_k
  double range_max = 200.0;
  double azimuth_error_arcsec = 100.0;    // bound on |error| of each azimuth
  double elevation_error_arcsec = 100.0;  // bound on |error| of each elevation
  // When set, the bounds are bound_sigmas * sigma instead of the two above.
  std::optional<AngleSigma> angle_sigma;
  double bound_sigmas = 3.0;
  AngleConventions angles;  // of the readings (Direction::reading)
  // Bound on the distance from the sighted point to its beacon (centring and pointing of a
  // target, metres): a direction at distance r is off by up to asin(target_error / r).
  double target_error = 0.0;
  // Bound on the error of each coordinate of beacon k (a survey's), metres: one per beacon, or
  // empty for none (the scene file's single number for all is written out as one per beacon).
  std::vector<double> beacon_error;
  double odometry_error = 0.01;  // bound on |error| of each travelled distance
  double model_noise = 0.0;  // alpha: each stop's sensor within alpha (Euclidean) of the straight
                             // move's end; every predicted distance then within alpha
  Mounting sensor_in_vehicle;
  bool tracked = true;  // measurement m is of the same beacon at every stop
  std::vector<Stop> stops;

  double beacon_error_at(std::size_t k) const {
    return k < beacon_error.size() ? beacon_error[k] : 0.0;
  }
  // Three beacons, three measurements per stop, no outliers: the three-beacon engine's scene.
  bool is_three_beacon() const;
};

// Which beacon triples lie on a line (docs/locate.md, "Many beacons"): those with
// |(b_j - b_i) x (b_k - b_i)| <= 1e-9 s^2, s the largest distance between two beacons. Such a
// triple spans no frame, and the many-beacon engine takes none as a base. The beacons must be
// finite and pairwise distinct (validate() checks this first).
class BeaconLines {
 public:
  explicit BeaconLines(const std::vector<Eigen::Vector3d>& beacons);
  bool collinear(int i, int j, int k) const {
    return collinear_[(static_cast<std::size_t>(i) * n_ + j) * n_ + k] != 0;
  }
  // At least as many beacons as any line holds: every set of more beacons than this holds a
  // triple that is not collinear (2 when no three are collinear, N when all are).
  int longest() const { return static_cast<int>(longest_line_.size()); }
  // The beacons of a line with longest() of them: those collinear with its first two.
  const std::vector<int>& longest_line() const { return longest_line_; }
  // The fewest measurements a stop with up to q spurious ones needs: three of beacons, and with
  // L >= 3 beacons on a line more than it holds, q + L + 1 (docs/locate.md, "Beacons on a line").
  int measurements_needed(int q) const { return longest() >= 3 ? q + longest() + 1 : q + 3; }

  // How the table's lines lie, which decides the many-beacon engine's bases (many_beacons.hpp).
  // The line of beacons i and j is they and every beacon the table calls collinear with both.
  enum class Layout {
    // The beacons joined by collinear triples (transitively) fall in groups whose every triple is
    // collinear: no beacon on two lines (none, one line, or lines side by side).
    kApart,
    // Not apart, but the three lines of the pairs of every collinear triple are one line, every
    // triple of which is collinear: two lines share at most one beacon (roads crossing at a prism).
    kCrossing,
    // Neither: beacons near collinear that the tolerance joins inconsistently.
    kTangled,
  };
  Layout layout() const { return layout_; }
  // The lines of three or more beacons, each its beacons in increasing order, the lines in the
  // order of their first two; empty when the layout is kTangled.
  const std::vector<std::vector<int>>& lines() const { return lines_; }

 private:
  void find_layout();

  std::size_t n_;
  std::vector<char> collinear_;  // [i][j][k]
  std::vector<int> longest_line_;
  Layout layout_ = Layout::kApart;
  std::vector<std::vector<int>> lines_;
};

// The beacons k[0], k[1], k[2] of the scene.
std::array<Eigen::Vector3d, 3> beacon_triple(const Scene& scene,
                                             const std::array<int, 3>& k = {0, 1, 2});

// The direction of a reading: the reading itself, and its approximate
// azimuth and elevation in degrees. Throws InvalidInput as reading_box does.
Direction measured_direction(const Reading& reading, const AngleConventions& conventions);

// Throws InvalidInput naming the offending field ("range", "stops[1].odometry",
// "beacons") for anything a computation cannot start from: non-finite numbers,
// a non-positive or reversed range, negative bounds, no stops, coincident beacons
// or all on one line, a stop of fewer than q + L + 1 measurements when L >= 3
// beacons lie on a line (BeaconLines), an odometry on the first stop or a
// missing one later.
void validate(const Scene& scene);

}  // namespace setloc
