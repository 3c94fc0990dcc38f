#include "setloc/locate/locate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <string>
#include <type_traits>

#include "budget.hpp"
#include "many_beacons.hpp"
#include "prediction.hpp"
#include "setloc/error.hpp"
#include "setloc/fp_environment.hpp"
#include "setloc/locate/pose.hpp"
#include "setloc/locate/set_observer.hpp"
#include "setloc/locate/target_error.hpp"
#include "sivia/paver.hpp"

namespace setloc {

// Candidates hold their box lists (a paving's worth): vectors of them must move, not copy, when
// they grow (a deadline's run spent most of its overtime copying boxes).
static_assert(std::is_nothrow_move_constructible_v<Candidate>);
static_assert(std::is_nothrow_move_constructible_v<StopResult>);

bool Candidate::contains(const Eigen::Vector3d& r) const {
  const sivia::Point<3> p{r[0], r[1], r[2]};
  if (box_list.empty()) return r_hull.contains(p);
  for (const DistanceBox& b : box_list)
    if (b.contains(p)) return true;
  return false;
}

const Candidate* LocateResult::unique_candidate() const {
  if (!world_T_vehicle || pose_stop < 0 || pose_candidate < 0) return nullptr;
  const auto stop = static_cast<std::size_t>(pose_stop);
  const auto index = static_cast<std::size_t>(pose_candidate);
  if (stop >= stops.size() || index >= stops[stop].candidates.size()) return nullptr;
  return &stops[stop].candidates[index];
}

std::optional<PoseWithCovariance> Candidate::pose_with_covariance() const {
  if (!world_T_vehicle || !covariance) return std::nullopt;
  return PoseWithCovariance{*world_T_vehicle, *covariance};
}

std::optional<PoseWithCovariance> LocateResult::pose_with_covariance() const {
  const Candidate* c = unique_candidate();
  return c ? c->pose_with_covariance() : std::nullopt;
}

const char* to_string(LocateStatus s) {
  switch (s) {
    case LocateStatus::kUnique:
      return "unique";
    case LocateStatus::kAmbiguous:
      return "ambiguous";
    case LocateStatus::kEmpty:
      return "empty";
    case LocateStatus::kIncomplete:
      return "incomplete";
  }
  return "incomplete";
}

std::string LocateOptions::invalid_reason() const {
  if (!(epsilon > 0.0) || !std::isfinite(epsilon)) return "epsilon: must be a finite number > 0";
  if (threads < 0 || threads > sivia::kMaxThreads)
    return "threads: must be from 0 to " + std::to_string(sivia::kMaxThreads);
  if (max_boxes < 1) return "max_boxes: must be >= 1";
  if (!(deadline_seconds > 0.0)) return "deadline_seconds: must be > 0";
  if (std::string why = covariance.invalid_reason(); !why.empty()) return "covariance." + why;
  return {};
}

namespace {

// The uniqueness certificate of each candidate of a stop: Krawczyk on the
// hull, and if that fails on the hull inflated by half its width, provided
// the inflated box stays inside the searched domain and meets no other
// candidate of the same association, so that a solution it proves is this
// candidate's.
void certify(const Scene& scene, int stop, const DistanceBox& domain,
             std::vector<Candidate>* candidates) {
  const StopIntervals intervals = stop_intervals(scene.stops[stop], scene);
  const IVector3 d2 = squared_beacon_distances(scene);
  // The candidates of each association by the lower end of their r0 hull, so that a candidate
  // is compared only with those that may meet its widened hull (thousands of candidates made
  // the pairwise comparison the call's longest part).
  const auto association_index = [](const Association& m) {
    return static_cast<int>(std::find(kAssociations.begin(), kAssociations.end(), m) -
                            kAssociations.begin());
  };
  std::vector<std::size_t> order(candidates->size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto key = [&](std::size_t i) {
    const Candidate& c = (*candidates)[i];
    return std::make_pair(association_index(c.association), c.r_hull[0].lo());
  };
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  for (auto& c : *candidates) {
    auto a = intervals.for_association(c.association);
    if (scene.target_error != 0.0) a = target_widened(a, c.r_hull, scene.target_error);
    c.uniqueness = krawczyk_distances(c.r_hull, a, d2);
    if (c.uniqueness != Uniqueness::kUnproven) continue;
    DistanceBox wide;
    for (int k = 0; k < 3; ++k) {
      const double grow = 0.5 * c.r_hull[k].width() + 1e-9 * c.r_hull[k].mag();
      wide[k] = Interval(c.r_hull[k].lo() - grow, c.r_hull[k].hi() + grow);
    }
    if (!wide.subset_of(domain)) continue;
    bool alone = true;
    const int group = association_index(c.association);
    auto it = std::lower_bound(order.begin(), order.end(), group,
                               [&](std::size_t i, int g) { return key(i).first < g; });
    for (; alone && it != order.end(); ++it) {
      const Candidate& o = (*candidates)[*it];
      if (key(*it).first != group || o.r_hull[0].lo() > wide[0].hi()) break;
      if (&o != &c && wide.intersects(o.r_hull)) alone = false;
    }
    if (!alone) continue;
    if (scene.target_error != 0.0) {
      a = target_widened(intervals.for_association(c.association), wide, scene.target_error);
    }
    if (krawczyk_distances(wide, a, d2) == Uniqueness::kProven) c.uniqueness = Uniqueness::kProven;
  }
}

}  // namespace

LocateResult locate(const Scene& scene, const LocateOptions& options) {
  const GuaranteedFloatingPoint fp;  // whatever the caller's thread had set (A3)
  const auto start = SetObserver::Clock::now();
  validate(scene);
  if (const std::string why = options.invalid_reason(); !why.empty()) {
    throw InvalidInput("options", why);
  }
  if (!scene.is_three_beacon()) {
    LocateResult many = locate_detail::locate_many(scene, options, start);
    many.stats.total_ms = locate_detail::ms_since(start);
    return many;
  }
  LocateResult result;
  const DistanceBox range = locate_detail::range_box(scene);

  // Stop 0: the six associations over the range box; later stops: each
  // candidate predicted through the odometry, updated with the new
  // measurements, until one candidate remains.
  SetObserver observer(scene, options, start);
  if (options.progress) options.progress({0, static_cast<int>(scene.stops.size()), 0, 0});
  // The observer keeps the boxes it predicts from; the result only when asked.
  const auto report = [&](StopResult s) {
    const auto stop = static_cast<int>(result.stops.size());
    for (auto& c : s.candidates) {
      if (c.world_T_vehicle) {
        c.covariance = pose_covariance(scene, stop, c.association, c.r, options.covariance);
      }
      c.matching.assign(c.association.begin(), c.association.end());
      c.distances = {c.r_hull[0], c.r_hull[1], c.r_hull[2]};
      c.r_all.assign(c.r.data(), c.r.data() + 3);
      // Without convergence the pose is the rigid fit at the component's centre, whose
      // triangles need not be congruent: the distances reported are the pose's own.
      if (c.world_T_vehicle && !c.newton_converged) {
        const Pose world_T_sensor = *c.world_T_vehicle * vehicle_T_sensor(scene.sensor_in_vehicle);
        for (int k = 0; k < 3; ++k)
          c.r_all[k] = (scene.beacons[k] - world_T_sensor.translation()).norm();
      }
    }
    result.stops.push_back(std::move(s));
  };
  // Memory that runs out (an address-space limit) is a limit like the others: the stop it cut
  // short is not reported, the stops before it are, and the run is incomplete.
  bool out_of_memory = false;
  const auto within_memory = [&](auto&& step) {
    try {
      return step();
    } catch (const std::bad_alloc&) {
      out_of_memory = true;
      return false;
    }
  };
  bool incomplete = !within_memory([&] { return observer.init(); });
  std::string why = out_of_memory
                        ? std::string(locate_detail::kOutOfMemory) + " during stop 0 (not reported)"
                        : observer.why();
  // Too many candidates are no answer: the stop is cut short, as by the other limits.
  std::size_t reported = 0;
  const auto within_candidates = [&](int stop) {
    const std::string limit =
        locate_detail::candidate_limit(observer.candidates().candidates.size(), reported);
    if (limit.empty()) return true;
    incomplete = true;
    why = limit + " during stop " + std::to_string(stop) + " (not reported)";
    return false;
  };
  if (!out_of_memory && within_candidates(0)) {
    reported += observer.candidates().candidates.size();
    report(observer.copy_candidates(options.keep_boxes));
  }
  for (int stop = 1; !incomplete && stop < static_cast<int>(scene.stops.size()); ++stop) {
    const StopResult& prev = result.stops.back();
    if (prev.candidates.empty()) break;
    if (prev.candidates.size() == 1 && !options.all_stops) break;
    if (options.progress) options.progress({stop, static_cast<int>(scene.stops.size()), 0, 0});
    observer.predict(
        locate_detail::odometry_interval(*scene.stops[stop].odometry, scene.odometry_error),
        decimal_bound(scene.model_noise));
    if (!within_memory([&] { return observer.update(stop); })) {
      if (out_of_memory) {
        incomplete = true;
        why = std::string(locate_detail::kOutOfMemory) + " during stop " + std::to_string(stop) +
              " (not reported)";
        break;
      }
      // A limit cut this stop short: its candidates would not be a superset.
      // Report the stops before it, which are complete.
      incomplete = true;
      why = observer.why() + " during stop " + std::to_string(stop) + " (not reported)";
      break;
    }
    if (!within_candidates(stop)) break;
    reported += observer.candidates().candidates.size();
    report(observer.copy_candidates(options.keep_boxes));
  }
  result.stats = observer.stats();

  // Certificates for the first and the last reported stop (the ones a user
  // acts on); stops in between say "not_checked". At later stops a solution
  // proven in an inflated box may be inconsistent with the history, so there
  // "proven" means at most one hypothesis in the candidate (docs/locate.md);
  // the inflation then only needs r > 0.
  const int last_stop = static_cast<int>(result.stops.size()) - 1;
  if (last_stop >= 0) certify(scene, 0, range, &result.stops[0].candidates);
  if (last_stop > 0) {
    certify(scene, last_stop,
            DistanceBox::filled(Interval(std::numeric_limits<double>::min(), detail::kInf)),
            &result.stops[last_stop].candidates);
  }
  locate_detail::decide_status(&result, incomplete, why, "the stated error bounds");
  result.stats.total_ms = locate_detail::ms_since(start);
  return result;
}

}  // namespace setloc
