#include "setloc/locate/set_observer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "budget.hpp"
#include "prediction.hpp"
#include "setloc/error.hpp"
#include "setloc/fp_environment.hpp"
#include "setloc/locate/distance_set.hpp"
#include "setloc/locate/target_error.hpp"
#include "setloc/p3p.hpp"
#include "setloc/planar/bearings_check.hpp"
#include "setloc/planar/ggt.hpp"
#include "sivia/components.hpp"
#include "sivia/paver.hpp"
#include "sivia/separator.hpp"

namespace setloc {
namespace {

using Clock = std::chrono::steady_clock;

// Everything one stop's candidates are built from.
struct StopContext {
  const Scene* scene;
  int stop = 0;
  StopIntervals intervals;
  std::array<Eigen::Vector3d, 3> directions;  // measured unit vectors
  IVector3 d2;
  Eigen::Vector3d d2_mid;
  EnclosureFrames frames;
};

StopContext stop_context(const Scene& scene, int stop) {
  StopContext c;
  c.scene = &scene;
  c.stop = stop;
  c.intervals = stop_intervals(scene.stops[stop], scene);
  for (int m = 0; m < 3; ++m) c.directions[m] = unit_vector(scene.stops[stop].measurements[m]);
  c.d2 = squared_beacon_distances(scene);
  for (int p = 0; p < 3; ++p) c.d2_mid[p] = c.d2[p].mid();
  c.frames = enclosure_frames(
      beacon_triple(scene), scene.sensor_in_vehicle,
      {{scene.beacon_error_at(0), scene.beacon_error_at(1), scene.beacon_error_at(2)},
       scene.target_error});
  return c;
}

using locate_detail::Budget;

struct PavedSet {
  sivia::Paving<3> paving;
  std::vector<sivia::Component<3>> components;  // of paving
  bool incomplete = false;
  std::string why;
};

// The paving of one set, stated once for every method: X (this stop's distance
// set, decided by the method's own separator), intersected with the union of
// the predicted boxes at later stops.
template <class Sep>
sivia::Paving<3> pave_set(const Sep& set, const DistanceBox& x0,
                          const std::vector<DistanceBox>* predicted, bool contract_to_prediction,
                          const sivia::PaverOptions& po) {
  if (predicted == nullptr) return sivia::pave_separated(set, x0, po);
  const sivia::BoxUnion<3> prediction(predicted);
  if (contract_to_prediction) {
    return sivia::pave_separated(sivia::intersection<3>(prediction, set), x0, po);
  }
  // bisect contracts nothing, the prediction included
  return sivia::pave_separated(sivia::intersection<3>(sivia::test_only<3>(prediction), set), x0,
                               po);
}

// Set inversion of one association's distance set over x0, optionally
// restricted to the union of predicted boxes, then its connected components.
PavedSet pave_association(const StopContext& ctx, const Association& m, const DistanceBox& x0,
                          const std::vector<DistanceBox>* predicted, const LocateOptions& options,
                          Budget* budget, LocateStats* stats) {
  const DistanceSet set(ctx.intervals.for_association(m), ctx.d2);
  const sivia::PaverOptions po = budget->paver_options(options, options.method);
  sivia::Paving<3> paving = counted_paving(
      [&]() -> sivia::Paving<3> {
        if (ctx.scene->target_error != 0.0) {
          // Each box against [a] widened for its own distances (target_error.hpp); hc4 has no
          // per-box form and takes the contract method's separator.
          const TargetDistanceSet target(ctx.intervals.for_association(m), ctx.d2,
                                         ctx.scene->target_error);
          if (options.method == PavingMethod::kBisect)
            return pave_set(sivia::test_only<3>(TargetNaturalTest(target)), x0, predicted, false,
                            po);
          return pave_set(target, x0, predicted, true, po);
        }
        switch (options.method) {
          case PavingMethod::kBisect:
            return pave_set(sivia::test_only<3>(NaturalDistanceTest(set)), x0, predicted, false,
                            po);
          case PavingMethod::kHc4: {
            const sivia::Hc4<3> hc4 = distance_hc4(set);
            return pave_set(sivia::separator<3>(hc4, hc4), x0, predicted, true, po);
          }
          case PavingMethod::kContract:
            break;
        }
        return pave_set(set, x0, predicted, true, po);
      },
      budget, stats);
  PavedSet out;
  if (paving.stats.incomplete()) {
    out.incomplete = true;
    out.why = sivia::why_incomplete(paving.stats.termination);
  }
  sivia::connected_components(paving, &out.components);
  out.paving = std::move(paving);
  return out;
}

bool holds_point(const sivia::Paving<3>& paving, const sivia::Component<3>& c,
                 const Eigen::Vector3d& r) {
  for (const std::uint32_t k : c.members) {
    const auto& pb = paving.box(k);
    bool in = true;
    for (int k = 0; k < 3 && in; ++k) {
      // a floating-point root is within ~1e-9 relative of the exact one
      const double tol = 1e-9 * std::fabs(r[k]);
      in = pb.box[k].lo() - tol <= r[k] && r[k] <= pb.box[k].hi() + tol;
    }
    if (in) return true;
  }
  return false;
}

// None when the component holds no pose: an empty sensor position is a proof that no pose of
// association m has its distances in the component's hull (enclosure.hpp).
std::optional<Candidate> make_candidate(const StopContext& ctx, const Association& m,
                                        const sivia::Paving<3>& paving,
                                        const sivia::Component<3>& comp,
                                        const std::vector<Eigen::Vector3d>& roots) {
  Candidate c;
  c.association = m;
  c.r_hull = comp.hull;
  c.boxes = comp.count;
  c.volume = comp.volume;
  const Eigen::Vector3d* seed_root = nullptr;
  for (const auto& root : roots) {
    if (holds_point(paving, comp, root)) {
      c.holds_root = true;
      seed_root = &root;
      break;
    }
  }
  c.enclosure = enclose_pose(ctx.frames, ctx.intervals.directions, m, c.r_hull);
  const IVector3& at = c.enclosure.sensor_position;
  if (at[0].is_empty() || at[1].is_empty() || at[2].is_empty()) return std::nullopt;
  // Newton-Raphson on the measured (central) a, from the root or the hull's centre.
  Eigen::Vector3d a;
  for (int p = 0; p < 3; ++p) {
    a[p] = 2.0 * ctx.directions[m[kBeaconPairs[p][0]]].dot(ctx.directions[m[kBeaconPairs[p][1]]]);
  }
  const Eigen::Vector3d start =
      seed_root ? *seed_root
                : Eigen::Vector3d(comp.hull[0].mid(), comp.hull[1].mid(), comp.hull[2].mid());
  Eigen::Vector3d r = start;
  if (const auto polished = newton_distances_in(a, ctx.d2_mid, start, comp.hull)) {
    r = *polished;
    c.newton_converged = true;
  }
  // Without convergence inside the component the pose is that of its centre.
  c.world_T_vehicle = world_T_vehicle(
      world_T_sensor_from_distances(beacon_triple(*ctx.scene), ctx.directions, m, r),
      ctx.scene->sensor_in_vehicle);
  c.r = r;
  // Kept for the next stop's prediction; dropped at the end unless asked for.
  c.box_list.reserve(comp.count);
  for (const std::uint32_t k : comp.members) c.box_list.push_back(paving.box(k).box);
  return c;
}

// P3P roots of the measured directions, per association, inside the range box.
std::array<std::vector<Eigen::Vector3d>, 6> p3p_roots(const StopContext& ctx) {
  std::array<std::vector<Eigen::Vector3d>, 6> out;
  std::vector<P3PAssociatedPose> sols;
  p3p_all_associations(ctx.directions, beacon_triple(*ctx.scene), &sols);
  for (const auto& s : sols) {
    for (int a = 0; a < 6; ++a) {
      if (kAssociations[a] == s.association) out[a].push_back(s.pose.lambda);
    }
  }
  return out;
}

int association_index(const Association& m) {
  for (int a = 0; a < 6; ++a)
    if (kAssociations[a] == m) return a;
  return 0;
}

// Every elevation interval holds 0: the planar case.
bool level_with_beacons(const StopContext& ctx) {
  for (const DirectionBox& d : ctx.intervals.directions) {
    if (!d.elevation.contains(0.0)) return false;
  }
  return true;
}

// GGT on the azimuths for every association; the sensor is level, its height
// that of the beacons' plane at the fix.
std::vector<PlanarFix> planar_fixes(const StopContext& ctx) {
  const Scene& s = *ctx.scene;
  const planar::Beacons b2 = {{{s.beacons[0].x(), s.beacons[0].y()},
                               {s.beacons[1].x(), s.beacons[1].y()},
                               {s.beacons[2].x(), s.beacons[2].y()}}};
  const Eigen::Vector3d n = (s.beacons[1] - s.beacons[0]).cross(s.beacons[2] - s.beacons[0]);
  std::vector<PlanarFix> out;
  for (const Association& m : kAssociations) {
    planar::Bearings bearings{};
    for (int k = 0; k < 3; ++k) {
      bearings[k] = std::atan2(ctx.directions[m[k]].y(), ctx.directions[m[k]].x());
    }
    const planar::Fix fix = planar::ggt(b2, bearings);
    PlanarFix pf;
    pf.association = m;
    pf.ok = fix.status == planar::FixStatus::kOk;
    pf.consistent = pf.ok && planar::unseen_bearing(b2, fix, bearings) < 0;
    pf.reliability = fix.reliability;
    if (pf.ok) {
      // Height of the beacons' plane at (x, y); their mean height if the plane is vertical.
      double z = (s.beacons[0].z() + s.beacons[1].z() + s.beacons[2].z()) / 3.0;
      if (std::fabs(n.z()) > 1e-12 * n.norm()) {
        z = s.beacons[0].z() -
            (n.x() * (fix.x - s.beacons[0].x()) + n.y() * (fix.y - s.beacons[0].y())) / n.z();
      }
      const Pose world_T_sensor(
          Eigen::AngleAxisd(fix.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
          Eigen::Vector3d(fix.x, fix.y, z));
      for (int k = 0; k < 3; ++k) pf.r[k] = (s.beacons[k] - world_T_sensor.translation()).norm();
      pf.world_T_vehicle = world_T_vehicle(world_T_sensor, s.sensor_in_vehicle);
    }
    out.push_back(pf);
  }
  return out;
}

// f(), its wall time added to *ms also when it throws (memory running out while paving).
template <class F>
auto timed(double* ms, F&& f) {
  struct Add {
    double* ms;
    Clock::time_point t;
    ~Add() { *ms += locate_detail::ms_since(t); }
  } add{ms, Clock::now()};
  return f();
}

// A candidate of the current stop moved to the next one: its boxes predicted
// one by one, their hull, and the associations it may have there.
struct Predicted {
  int parent = 0;
  std::vector<DistanceBox> boxes;
  DistanceBox hull;
};

}  // namespace

struct SetObserver::Impl {
  const Scene* scene;
  LocateOptions options;
  Budget budget;
  DistanceBox range;
  LocateStats stats;
  StopContext ctx;  // of the current stop
  StopResult current;
  std::vector<Predicted> predictions;
  bool predicted = false;  // predict() ran since the last stop was kept
  bool incomplete = false;
  std::string why;

  Impl(const Scene& s, const LocateOptions& o, Clock::time_point start)
      : scene(&s),
        options(o),
        budget(o, start, /*adaptive=*/true),
        range(locate_detail::range_box(s)) {
    ctx.stop = -1;
  }

  // Predictions that may hold one hypothesis, paved as one set: the predictions whose hulls meet
  // (touching included), transitively, among those of one association (tracked) or all
  // (untracked). Paved one by one, two parents whose predicted sets overlap gave the same region
  // twice, as two candidates, and an ambiguity where one pose was left; untracked, the copies
  // multiplied at every stop. A prediction alone is paved as before: its hull and its boxes.
  struct Cluster {
    Association association{};         // tracked: the parents'
    std::vector<std::size_t> members;  // indices into predictions, increasing
    std::vector<DistanceBox> merged;   // the members' boxes, when there are several
    DistanceBox hull = DistanceBox::empty();
  };

  // The boxes a cluster paves within: a lone prediction's own, not a copy.
  const std::vector<DistanceBox>& boxes_of(const Cluster& cl) const {
    return cl.members.size() == 1 ? predictions[cl.members.front()].boxes : cl.merged;
  }

  // The pairs whose hulls meet are found by a sweep over the hulls sorted by their lower r0: a
  // hull is compared only with those whose r0 may meet its own. The clusters depend only on which
  // pairs meet (each one's root is its lowest index), not on the order they are found in.
  std::vector<Cluster> clusters() const {
    const std::size_t n = predictions.size();
    std::vector<std::size_t> root(n);
    for (std::size_t i = 0; i < n; ++i) root[i] = i;
    const auto find = [&](std::size_t i) {
      while (root[i] != i) i = root[i] = root[root[i]];
      return i;
    };
    const auto association = [&](std::size_t i) {
      return current.candidates[predictions[i].parent].association;
    };
    std::vector<std::size_t> by_lo;
    by_lo.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      if (!predictions[i].hull.is_empty()) by_lo.push_back(i);  // an empty hull meets nothing
    const auto r0 = [&](std::size_t i) { return predictions[i].hull[0]; };
    std::sort(by_lo.begin(), by_lo.end(), [&](std::size_t a, std::size_t b) {
      return r0(a).lo() < r0(b).lo() || (r0(a).lo() == r0(b).lo() && a < b);
    });
    for (std::size_t s = 0; s < by_lo.size(); ++s) {
      const std::size_t i = by_lo[s];
      for (std::size_t t = s + 1; t < by_lo.size() && r0(by_lo[t]).lo() <= r0(i).hi(); ++t) {
        const std::size_t j = by_lo[t];
        if (scene->tracked && association(i) != association(j)) continue;
        if (intersect(predictions[i].hull, predictions[j].hull).is_empty()) continue;
        const std::size_t a = find(i), b = find(j);
        if (a != b) root[std::max(a, b)] = std::min(a, b);  // the root is the lowest index
      }
    }
    std::vector<Cluster> out;
    std::vector<std::size_t> at(n, n);  // cluster of each root
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t r = find(i);
      if (at[r] == n) {
        at[r] = out.size();
        out.emplace_back();
        out.back().association = association(i);
      }
      Cluster& cl = out[at[r]];
      cl.members.push_back(i);
      cl.hull = hull(cl.hull, predictions[i].hull);
    }
    for (Cluster& cl : out) {
      if (cl.members.size() == 1) continue;
      for (const std::size_t i : cl.members)
        cl.merged.insert(cl.merged.end(), predictions[i].boxes.begin(), predictions[i].boxes.end());
    }
    return out;
  }

  // The first parent in the cluster with a predicted box that meets one of the candidate's boxes
  // (each of its boxes meets the union of the predicted boxes). The candidate's boxes are sorted
  // by their lower r0, so a predicted box is compared only with those whose r0 may meet its own.
  int parent_of(const Cluster& cl, const Candidate& cand) const {
    std::vector<std::pair<double, std::size_t>> by_lo;
    by_lo.reserve(cand.box_list.size());
    double widest = 0.0;
    for (std::size_t k = 0; k < cand.box_list.size(); ++k) {
      by_lo.emplace_back(cand.box_list[k][0].lo(), k);
      widest = std::max(widest, cand.box_list[k][0].width());
    }
    std::sort(by_lo.begin(), by_lo.end());
    for (const std::size_t i : cl.members) {
      for (const DistanceBox& b : predictions[i].boxes) {
        if (intersect(b, cand.r_hull).is_empty()) continue;
        auto it = std::lower_bound(by_lo.begin(), by_lo.end(),
                                   std::make_pair(b[0].lo() - widest, std::size_t{0}));
        for (; it != by_lo.end() && it->first <= b[0].hi(); ++it)
          if (!intersect(b, cand.box_list[it->second]).is_empty()) return predictions[i].parent;
      }
    }
    return predictions[cl.members.front()].parent;
  }

  // One stop's candidates with a method: at stop 0 (first) the six
  // associations over the range box; later each prediction paved again with
  // the associations it may have at this stop, inside its predicted boxes.
  StopResult pave_stop(const StopContext& c, bool first, PavingMethod method, bool* cut,
                       std::string* cut_why) {
    LocateOptions o = options;
    o.method = method;
    StopResult out;
    const auto roots = p3p_roots(c);
    auto add = [&](const Association& m, const PavedSet& set, int parent) {
      if (set.incomplete) {
        *cut = true;
        *cut_why = set.why;
      }
      const std::size_t before = out.candidates.size();
      for (const auto& comp : set.components) {
        std::optional<Candidate> cand =
            make_candidate(c, m, set.paving, comp, roots[association_index(m)]);
        if (!cand) continue;  // no pose hypothesis
        out.boxes += comp.count;
        cand->parent = parent;
        out.candidates.push_back(std::move(*cand));
      }
      return out.candidates.size() - before;
    };
    if (first) {
      for (int a = 0; a < 6; ++a) {
        PavedSet set = timed(&stats.paving_ms, [&] {
          return pave_association(c, kAssociations[a], range, nullptr, o, &budget, &stats);
        });
        add(kAssociations[a], set, -1);
        // The cross-check of the guarantee: every exact root inside the range box is covered.
        for (const auto& root : roots[a]) {
          bool in_range = true;
          for (int k = 0; k < 3; ++k) in_range = in_range && range[k].interior_contains(root[k]);
          if (!in_range) continue;
          bool covered = false;
          for (const auto& comp : set.components)
            covered = covered || holds_point(set.paving, comp, root);
          if (!covered && !set.incomplete) ++stats.uncovered_roots;
        }
      }
    } else {
      for (const Cluster& cl : clusters()) {
        if (*cut) break;
        std::vector<Association> assocs;
        if (scene->tracked) {
          assocs.push_back(cl.association);
        } else {
          assocs.assign(kAssociations.begin(), kAssociations.end());
        }
        for (const Association& m : assocs) {
          PavedSet set = timed(&stats.paving_ms, [&] {
            return pave_association(c, m, cl.hull, &boxes_of(cl), o, &budget, &stats);
          });
          const std::size_t added = add(m, set, predictions[cl.members.front()].parent);
          if (cl.members.size() > 1) {
            // Each candidate from the first parent whose predicted boxes meet its own.
            for (std::size_t i = out.candidates.size() - added; i < out.candidates.size(); ++i)
              out.candidates[i].parent = parent_of(cl, out.candidates[i]);
          }
          if (*cut) break;
        }
      }
    }
    out.planar = level_with_beacons(c);
    if (out.planar) out.planar_fixes = planar_fixes(c);
    return out;
  }

  // Paves a stop, and before an empty result is kept, paves it again with
  // bisect, which shares no code with the separator beyond the interval core.
  // Boxes it finds replace the empty result and are counted in
  // stats.empty_overturned (always 0 unless the fast method lost a solution).
  bool advance(int stop, bool first) {
    StopContext c = stop_context(*scene, stop);
    bool cut = false;
    std::string cut_why;
    StopResult next = pave_stop(c, first, options.method, &cut, &cut_why);
    if (!cut && next.candidates.empty() && options.method != PavingMethod::kBisect) {
      ++stats.empty_rechecked;
      next = pave_stop(c, first, PavingMethod::kBisect, &cut, &cut_why);
      if (cut) {
        cut_why += " while checking with bisect that the stop has no solution";
      } else if (!next.candidates.empty()) {
        ++stats.empty_overturned;
      }
    }
    if (cut) {
      incomplete = true;
      why = cut_why;
      // A stop cut short would not be a superset: keep the previous one,
      // except at stop 0 where there is none (its candidates are reported as
      // what was found, under "incomplete").
      if (!first) return false;
    }
    ctx = std::move(c);
    current = std::move(next);
    predictions.clear();
    predicted = false;
    return !cut;
  }
};

namespace {

// The scene and options as locate() takes them, three beacons only (locate() runs scenes of
// more through its own engine); throws InvalidInput otherwise.
const Scene& checked(const Scene& scene, const LocateOptions& options) {
  validate(scene);
  if (const std::string why = options.invalid_reason(); !why.empty()) {
    throw InvalidInput("options", why);
  }
  if (!scene.is_three_beacon()) {
    throw InvalidInput("scene",
                       "the set observer runs the three-beacon engine (three beacons, "
                       "three measurements per stop); locate() takes this scene");
  }
  return scene;
}

}  // namespace

SetObserver::SetObserver(const Scene& scene, const LocateOptions& options, Clock::time_point start)
    : impl_(std::make_unique<Impl>(checked(scene, options), options, start)) {}

SetObserver::~SetObserver() = default;

bool SetObserver::init() {
  const GuaranteedFloatingPoint fp;  // A3, whatever the caller set
  if (impl_->ctx.stop != -1) throw std::logic_error("SetObserver::init(): called twice");
  return impl_->advance(0, true);
}

void SetObserver::predict(const Interval& delta, const Interval& alpha) {
  const GuaranteedFloatingPoint fp;  // A3, whatever the caller set
  Impl& s = *impl_;
  if (s.ctx.stop == -1) throw std::logic_error("SetObserver::predict(): before init()");
  if (delta.is_empty() || !delta.is_bounded()) {
    throw InvalidInput("predict: delta", "the travelled distance must be a bounded interval");
  }
  if (alpha.is_empty() || !(alpha.hi() >= 0.0) || !std::isfinite(alpha.hi())) {
    throw InvalidInput("predict: alpha", "the model noise bound alpha.hi() must be finite, >= 0");
  }
  // A drift of at most alpha.hi() either way (eq. 13).
  const Interval noise(-alpha.hi(), alpha.hi());
  s.predictions.clear();
  s.predicted = true;
  for (std::size_t ci = 0; ci < s.current.candidates.size(); ++ci) {
    const Candidate& cand = s.current.candidates[ci];
    // x-components of beacon k's direction at the current stop.
    IVector3 c;
    for (int k = 0; k < 3; ++k) {
      const DirectionBox& d = s.ctx.intervals.directions[cand.association[k]];
      c[k] = cos(d.elevation) * cos(d.azimuth);
    }
    Predicted p;
    p.parent = static_cast<int>(ci);
    p.boxes.reserve(cand.box_list.size());
    p.hull = DistanceBox::empty();
    const double target_error = s.ctx.scene->target_error;
    for (const DistanceBox& b : cand.box_list) {
      if (target_error != 0.0) {
        // the x-component of the direction to the beacon is within target_angle of the measured
        IVector3 ct;
        for (int k = 0; k < 3; ++k) {
          const double t = target_angle(target_error, b[k]);
          ct[k] = intersect(c[k] + Interval(-t, t), Interval(-1.0, 1.0));
        }
        p.boxes.push_back(locate_detail::predict(b, ct, delta, noise));
      } else {
        p.boxes.push_back(locate_detail::predict(b, c, delta, noise));
      }
      p.hull = hull(p.hull, p.boxes.back());
    }
    // The range bounds the initial box only (Bouvet & Garcia 2001, eq. 12):
    // later stops keep every predicted distance, however near a beacon.
    if (p.hull.is_empty()) continue;
    if (s.options.prediction == Prediction::kHull) p.boxes.assign(1, p.hull);
    s.predictions.push_back(std::move(p));
  }
}

bool SetObserver::update(int stop) {
  const GuaranteedFloatingPoint fp;  // A3, whatever the caller set
  Impl& s = *impl_;
  if (s.ctx.stop == -1) throw std::logic_error("SetObserver::update(): before init()");
  if (!s.predicted) throw std::logic_error("SetObserver::update(): without predict() first");
  if (stop <= s.ctx.stop || stop >= static_cast<int>(s.scene->stops.size())) {
    throw InvalidInput("update: stop", "must be after the current stop (" +
                                           std::to_string(s.ctx.stop) + ") and before " +
                                           std::to_string(s.scene->stops.size()) + ", not " +
                                           std::to_string(stop));
  }
  return s.advance(stop, false);
}

const StopResult& SetObserver::candidates() const { return impl_->current; }

StopResult SetObserver::copy_candidates(bool with_boxes) {
  StopResult& current = impl_->current;
  if (with_boxes) return current;
  // The box lists step aside for the copy and come back after it, even if it throws.
  struct Aside {
    StopResult& from;
    std::vector<std::vector<DistanceBox>> lists;
    explicit Aside(StopResult& s) : from(s) {
      lists.reserve(s.candidates.size());
      for (Candidate& c : s.candidates) lists.push_back(std::move(c.box_list));
    }
    ~Aside() {
      for (std::size_t i = 0; i < lists.size(); ++i)
        from.candidates[i].box_list = std::move(lists[i]);
    }
    Aside(const Aside&) = delete;
    Aside& operator=(const Aside&) = delete;
  } aside(current);
  return current;
}
int SetObserver::stop() const { return impl_->ctx.stop; }
bool SetObserver::incomplete() const { return impl_->incomplete; }
const std::string& SetObserver::why() const { return impl_->why; }
const LocateStats& SetObserver::stats() const { return impl_->stats; }

}  // namespace setloc
