// Guaranteed 3-D initial localization from unlabelled beacons (Bouvet & Garcia 2001):
// stop 0: R(0) = union over the six associations of {r in [range]^3 : g(r) in [a]}
// (eq. 9, 11), split into connected components (candidates); later stops: each
// candidate predicted through the odometry (eq. 13-16) and updated with the new
// measurements, until one candidate remains. Every r consistent with the data
// within the bounds lies in the union of the candidates (outward rounding).
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "setloc/interval.hpp"
#include "setloc/locate/certificate.hpp"
#include "setloc/locate/covariance.hpp"
#include "setloc/locate/distance_box.hpp"
#include "setloc/locate/enclosure.hpp"
#include "setloc/locate/pose.hpp"
#include "setloc/measurement.hpp"
#include "setloc/scene.hpp"

namespace setloc {

// How each distance set is paved (include/setloc/locate/distance_set.hpp).
enum class PavingMethod {
  kContract,  // DistanceSet's separator: the ring projection and test (the default)
  kBisect,    // the paper's plain SIVIA: natural inclusion function, bisection only
  kHc4,       // HC4Revise on the polynomial form: an independent contractor, for cross-checks
};

enum class Prediction {
  kBoxes,  // keep every predicted box (less inflation)
  kHull,   // one hull per candidate, as in Bouvet & Garcia 2001, §4.1
};

// The names the command (--method, --prediction) and the Python module give them.
inline constexpr std::pair<const char*, PavingMethod> kPavingMethodNames[] = {
    {"contract", PavingMethod::kContract},
    {"bisect", PavingMethod::kBisect},
    {"hc4", PavingMethod::kHc4}};
inline constexpr std::pair<const char*, Prediction> kPredictionNames[] = {
    {"boxes", Prediction::kBoxes}, {"hull", Prediction::kHull}};

// How far a run has come, for a progress display (LocateOptions::progress).
struct LocateProgress {
  int stop = 0;           // the stop being processed, from 0
  int stops = 0;          // stops in the scene
  std::size_t done = 0;   // many beacons: beacon triples of this stop searched so far
  std::size_t total = 0;  // many beacons: beacon triples of this stop (0 with three beacons)
};

struct LocateOptions {
  PavingMethod method = PavingMethod::kContract;
  Prediction prediction = Prediction::kBoxes;
  double epsilon = 0.1;               // boxes narrower than this are not bisected (metres)
  int threads = 0;                    // 0: all cores once a paving needs them (set_observer.cpp)
  std::size_t max_boxes = 1'000'000;  // boxes evaluated, whole run; beyond: incomplete
  double deadline_seconds = 120.0;    // whole run (pavings stop at 0.6 of it); beyond: incomplete
                                      // (1e9 or more: none)
  // A stop requested through its std::stop_source (another thread, a signal's flag) ends the run
  // as the deadline does: incomplete, "a stop was requested". Default: none can be.
  std::stop_token stop;
  bool all_stops = false;        // go on after a unique candidate
  bool keep_boxes = false;       // return each candidate's boxes (pictures)
  CovarianceOptions covariance;  // the angle and beacon sigmas of each pose's covariance
  // Called on the calling thread: with three beacons as each stop begins, with many beacons
  // before each beacon triple a stop searches (often: keep it cheap; an empty stop searched again
  // with bisect counts its triples again from 0). Empty: none. It runs inside the engine's
  // floating-point settings (rounding, no flush to zero): it must not change them. What it throws
  // ends the run (std::bad_alloc as a memory limit where the engine catches it): better not throw.
  std::function<void(const LocateProgress&)> progress;

  // Empty when valid; else what is wrong ("epsilon: must be > 0").
  std::string invalid_reason() const;
};

enum class LocateStatus { kUnique, kAmbiguous, kEmpty, kIncomplete };
const char* to_string(LocateStatus s);

struct Candidate {
  Association association{};  // at this stop: m_k of beacon k
  DistanceBox r_hull;         // hull of the component
  std::size_t boxes = 0;
  double volume = 0.0;  // total volume of its boxes (m^3)
  int parent =
      -1;  // index of the candidate it came from at the previous stop (the first of several)
  bool holds_root = false;                          // a P3P root of the measured angles lies in it
  Uniqueness uniqueness = Uniqueness::kNotChecked;  // checked at the first and last stop
  PoseEnclosure enclosure;                          // every pose of the component is inside
  // Newton-Raphson from inside the component, and the distances it was computed from.
  std::optional<Pose> world_T_vehicle;
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  bool newton_converged = false;  // false: the pose is that of the hull's centre
  // First order (covariance.hpp), at the root of this stop's measured angles that Newton
  // reaches from r: r itself with newton_converged, else the root nearest the hull's centre.
  std::optional<PoseCovariance> covariance;
  std::vector<DistanceBox> box_list;  // only with LocateOptions::keep_boxes

  // Every scene, three beacons or many (docs/locate.md, "Many beacons"): beacon k is seen as
  // measurement matching[k] at this stop (-1: unseen or not matched); `spurious` lists the
  // measurements taken as of no beacon; `distances` is the hull of the distance to every beacon
  // and r_all the distance to every beacon at the pose. With three beacons, three measurements
  // and no outliers they are association, {}, r_hull and r.
  std::vector<int> matching;
  std::vector<int> spurious;
  std::vector<Interval> distances;
  // A std::vector, not an Eigen::VectorXd: Eigen's dynamic allocation depends on the consumer's
  // -m flags (under -mavx it frees with its own aligned scheme what the library allocated with
  // malloc), so no public type holds one.
  std::vector<double> r_all;
  // The beacons and measurements the distance boxes (r_hull, box_list, r) are of: the base
  // triple the component was paved on. association maps these beacons to these measurements:
  // beacon base_beacons[i] is measurement base_measurements[association[i]].
  std::array<int, 3> base_beacons{0, 1, 2};
  std::array<int, 3> base_measurements{0, 1, 2};

  // Whether the distances r lie in one of its (closed) boxes; without box_list, in its hull.
  bool contains(const Eigen::Vector3d& r) const;
  // The pose and its covariance together, when both exist.
  std::optional<PoseWithCovariance> pose_with_covariance() const;
};

// The planar fast path (docs/locate.md): when every elevation is within its
// bound of zero, the improved GGT on the azimuths for one association, the
// sensor level with the plane of the beacons. A point estimate, not an enclosure.
struct PlanarFix {
  Association association{};
  bool ok = false;  // false: singular geometry for this association
  // The fix sees every beacon within a quarter turn of its azimuth (planar::unseen_bearing): with
  // false, no level pose gives these azimuths (the fix sees a beacon half a turn off).
  bool consistent = false;
  Pose world_T_vehicle;                         // sensor height from the beacons' plane
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  // the distances of that pose
  double reliability = 0.0;                     // ToTal's 1/|D| of the fix
};

struct StopResult {
  std::size_t boxes = 0;  // boxes in the subpaving after this stop
  std::vector<Candidate> candidates;
  // Every elevation within its bound of 0: the sensor may be level with the
  // beacons, where heights are ill-conditioned. The candidates stay the
  // guaranteed answer; planar_fixes adds the GGT fix of each association.
  bool planar = false;
  std::vector<PlanarFix> planar_fixes;
};

struct LocateStats {
  std::size_t boxes_evaluated = 0;
  std::size_t bisections = 0;
  // P3P roots of the measured angles inside the range box at stop 0 that no
  // candidate of their association holds: always 0 unless the guarantee broke.
  std::size_t uncovered_roots = 0;
  // Stops whose paving came out empty and were paved again with the natural
  // inclusion function (bisect) before "empty" was reported, and of those the
  // ones where bisect found boxes (they are reported instead): always 0
  // unless the fast method lost a solution.
  std::size_t empty_rechecked = 0;
  std::size_t empty_overturned = 0;
  // Many-beacon scenes (docs/locate.md): base associations skipped because a beacon pair cannot
  // show its measured angle within the range, refuted by the search box's first evaluation,
  // and paved.
  std::size_t bases_pruned = 0;
  std::size_t bases_refuted = 0;
  std::size_t bases_paved = 0;
  double paving_ms = 0.0;
  double total_ms = 0.0;
};

struct LocateResult {
  LocateStatus status = LocateStatus::kEmpty;
  std::vector<StopResult> stops;  // every processed stop
  LocateStats stats;
  // With kUnique: the pose at stop pose_stop, of candidate pose_candidate there (which holds
  // its association and distances).
  std::optional<Pose> world_T_vehicle;
  int pose_stop = -1;
  int pose_candidate = -1;
  // That candidate; null without a pose or when the indices are out of range.
  const Candidate* unique_candidate() const;
  // That candidate's pose with its covariance.
  std::optional<PoseWithCovariance> pose_with_covariance() const;
  std::string message;  // why empty / incomplete, in words
};

// Throws InvalidInput for a scene validate() rejects or invalid options.
LocateResult locate(const Scene& scene, const LocateOptions& options = {});

}  // namespace setloc
