#include "setloc/locate/locate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "distance_problem.hpp"
#include "setloc/error.hpp"
#include "setloc/p3p.hpp"
#include "setloc/planar/ggt.hpp"
#include "sivia/components.hpp"
#include "sivia/paver.hpp"

namespace setloc {

using locate_detail::Box3;

bool Candidate::contains(const Eigen::Vector3d& r) const {
  const auto in = [&r](const RBox& b) {
    return b[0].contains(r[0]) && b[1].contains(r[1]) && b[2].contains(r[2]);
  };
  if (box_list.empty()) return in(r_hull);
  for (const RBox& b : box_list)
    if (in(b)) return true;
  return false;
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
  if (threads < 0) return "threads: must be >= 0";
  if (max_boxes < 1) return "max_boxes: must be >= 1";
  if (!(deadline_seconds > 0.0)) return "deadline_seconds: must be > 0";
  return {};
}

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Everything one stop's candidates are built from.
struct StopContext {
  const Scene* scene;
  int stop = 0;
  StopIntervals intervals;
  std::array<Eigen::Vector3d, 3> directions;  // measured unit vectors
  std::array<Interval, 3> d2;
  Eigen::Vector3d d2_mid;
};

StopContext stop_context(const Scene& scene, int stop) {
  StopContext c;
  c.scene = &scene;
  c.stop = stop;
  c.intervals = stop_intervals(scene.stops[stop], scene);
  for (int m = 0; m < 3; ++m) c.directions[m] = unit_vector(scene.stops[stop].measurements[m]);
  c.d2 = squared_beacon_distances(scene);
  for (int p = 0; p < 3; ++p) c.d2_mid[p] = c.d2[p].mid();
  return c;
}

// The paving budget shared by every set inversion of a run.
class Budget {
 public:
  Budget(const LocateOptions& o, Clock::time_point start)
      : remaining_(o.max_boxes),
        deadline_(start + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(o.deadline_seconds))) {}
  sivia::PaverOptions paver_options(const LocateOptions& o) const {
    sivia::PaverOptions p;
    p.mode = o.method == PavingMethod::kContract ? sivia::Mode::kContract : sivia::Mode::kBisect;
    p.epsilon = o.epsilon;
    p.threads = o.threads;
    p.max_evaluations = std::max<std::uint64_t>(remaining_, 1);
    p.max_boxes = std::max<std::size_t>(remaining_, 1);
    p.deadline = deadline_;
    return p;
  }
  void spend(std::uint64_t evaluations) {
    remaining_ = evaluations >= remaining_ ? 0 : remaining_ - evaluations;
  }
  bool exhausted() const { return remaining_ == 0 || Clock::now() >= deadline_; }

 private:
  std::uint64_t remaining_;
  Clock::time_point deadline_;
};

struct PavedSet {
  sivia::Paving<3> paving;
  std::vector<sivia::Component<3>> components;  // of paving
  bool incomplete = false;
  std::string why;
};

// Set inversion of one association's system over x0, optionally restricted to
// the union of predicted boxes, then its connected components.
PavedSet pave_association(const StopContext& ctx, const Association& m, const Box3& x0,
                          const std::vector<Box3>* predicted, const LocateOptions& options,
                          Budget* budget, LocateStats* stats) {
  const auto system = locate_detail::distance_system(ctx.intervals.for_association(m), ctx.d2);
  const sivia::PaverOptions po = budget->paver_options(options);
  sivia::Paving<3> paving;
  const locate_detail::DistanceContractor distance_ctc(system);
  if (predicted == nullptr) {
    if (options.method == PavingMethod::kContract) {
      paving = sivia::pave(locate_detail::DistanceTest(system), distance_ctc, x0, po);
    } else {
      paving = sivia::pave(locate_detail::NaturalDistanceTest(system), x0, po);
    }
  } else {
    const locate_detail::UnionOfBoxesContractor in_union(predicted);
    const locate_detail::UnionOfBoxesTest union_test(predicted);
    if (options.method == PavingMethod::kContract) {
      paving = sivia::pave(
          sivia::intersection_test<3>(union_test, locate_detail::DistanceTest(system)),
          sivia::sequence<3>(in_union, distance_ctc), x0, po);
    } else {
      paving = sivia::pave(
          sivia::intersection_test<3>(union_test, locate_detail::NaturalDistanceTest(system)), x0,
          po);
    }
  }
  stats->boxes_evaluated += paving.stats.boxes_evaluated;
  stats->bisections += paving.stats.bisections;
  budget->spend(paving.stats.boxes_evaluated);
  PavedSet out;
  if (paving.stats.incomplete()) {
    out.incomplete = true;
    out.why = std::string("the ") + sivia::to_string(paving.stats.termination) + " was reached";
  }
  sivia::connected_components(paving, &out.components);
  out.paving = std::move(paving);
  return out;
}

RBox rbox(const Box3& b) { return {b[0], b[1], b[2]}; }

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

Candidate make_candidate(const StopContext& ctx, const Association& m, const sivia::Paving<3>& paving,
                         const sivia::Component<3>& comp, const std::vector<Eigen::Vector3d>& roots) {
  Candidate c;
  c.association = m;
  c.r_hull = rbox(comp.hull);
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
  c.enclosure = enclose_pose(ctx.scene->beacons, ctx.intervals.directions, m, c.r_hull,
                             ctx.scene->sensor_in_vehicle);
  // Newton-Raphson on the measured (central) a, from the root or the hull's centre.
  Eigen::Vector3d a;
  for (int p = 0; p < 3; ++p) {
    a[p] = 2.0 * ctx.directions[m[kBeaconPairs[p][0]]].dot(ctx.directions[m[kBeaconPairs[p][1]]]);
  }
  const Eigen::Vector3d start =
      seed_root ? *seed_root : Eigen::Vector3d(comp.hull[0].mid(), comp.hull[1].mid(), comp.hull[2].mid());
  Eigen::Vector3d r = start;
  if (const auto polished = newton_distances(a, ctx.d2_mid, start)) {
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const double slack = 1e-6 * (*polished)[k] + 1e-9;
      inside = inside && comp.hull[k].lo() - slack <= (*polished)[k] &&
               (*polished)[k] <= comp.hull[k].hi() + slack;
    }
    if (inside) {
      r = *polished;
      c.newton_converged = true;
    }
  }
  // Without convergence inside the component the pose is that of its centre.
  c.pose = vehicle_pose(world_T_sensor_from_distances(ctx.scene->beacons, ctx.directions, m, r),
                        ctx.scene->sensor_in_vehicle, r, m);
  // Kept for the next stop's prediction; dropped at the end unless asked for.
  c.box_list.reserve(comp.count);
  for (const std::uint32_t k : comp.members) c.box_list.push_back(rbox(paving.box(k).box));
  return c;
}

// The uniqueness certificate of each candidate of a stop: Krawczyk on the
// hull, and if that fails on the hull inflated by half its width, provided
// the inflated box stays inside the searched domain and meets no other
// candidate of the same association, so that a solution it proves is this
// candidate's.
void certify(const StopContext& ctx, const Box3& domain, std::vector<Candidate>* candidates) {
  for (auto& c : *candidates) {
    const auto a = ctx.intervals.for_association(c.association);
    c.uniqueness = krawczyk_distances(c.r_hull, a, ctx.d2);
    if (c.uniqueness != Uniqueness::kUnproven) continue;
    Box3 wide;
    for (int k = 0; k < 3; ++k) {
      const double grow = 0.5 * c.r_hull[k].width() + 1e-9 * c.r_hull[k].mag();
      wide[k] = Interval(c.r_hull[k].lo() - grow, c.r_hull[k].hi() + grow);
    }
    if (!wide.subset_of(domain)) continue;
    bool alone = true;
    for (const auto& o : *candidates) {
      if (&o != &c && o.association == c.association && wide.intersects(Box3(o.r_hull))) alone = false;
    }
    if (!alone) continue;
    if (krawczyk_distances(wide.intervals(), a, ctx.d2) == Uniqueness::kProven) c.uniqueness = Uniqueness::kProven;
  }
}

// P3P roots of the measured directions, per association, inside the range box.
std::array<std::vector<Eigen::Vector3d>, 6> p3p_roots(const StopContext& ctx) {
  std::array<std::vector<Eigen::Vector3d>, 6> out;
  std::vector<P3PAssociatedPose> sols;
  p3p_all_associations(ctx.directions, ctx.scene->beacons, &sols);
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
    pf.reliability = fix.reliability;
    if (pf.ok) {
      // Height of the beacons' plane at (x, y); their mean height if the plane is vertical.
      double z = (s.beacons[0].z() + s.beacons[1].z() + s.beacons[2].z()) / 3.0;
      if (std::fabs(n.z()) > 1e-12 * n.norm()) {
        z = s.beacons[0].z() - (n.x() * (fix.x - s.beacons[0].x()) + n.y() * (fix.y - s.beacons[0].y())) / n.z();
      }
      Eigen::Isometry3d world_T_sensor = Eigen::Isometry3d::Identity();
      world_T_sensor.linear() = Eigen::AngleAxisd(fix.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      world_T_sensor.translation() = Eigen::Vector3d(fix.x, fix.y, z);
      Eigen::Vector3d r;
      for (int k = 0; k < 3; ++k) r[k] = (s.beacons[k] - world_T_sensor.translation()).norm();
      pf.pose = vehicle_pose(world_T_sensor, s.sensor_in_vehicle, r, m);
    }
    out.push_back(pf);
  }
  return out;
}

// One stop's candidates and whether a limit cut the stop short.
struct StopUpdate {
  StopResult stop;
  bool incomplete = false;
  std::string why;
};

// The update of one stop with the given method: at stop 0 (prev == nullptr)
// the six associations over the range box; later, every candidate of prev
// predicted through the odometry (eq. 13) and paved again, with the
// associations it may have at this stop, inside its predicted boxes.
StopUpdate update_stop(const StopContext& ctx, const StopContext* prev_ctx, const StopResult* prev,
                       const Box3& range, const LocateOptions& options, PavingMethod method,
                       Budget* budget, LocateStats* stats, double* paving_ms) {
  LocateOptions o = options;
  o.method = method;
  StopUpdate u;
  const auto roots = p3p_roots(ctx);
  auto add = [&](const Association& m, const PavedSet& set, int parent) {
    if (set.incomplete) {
      u.incomplete = true;
      u.why = set.why;
    }
    for (const auto& comp : set.components) {
      u.stop.boxes += comp.count;
      Candidate c = make_candidate(ctx, m, set.paving, comp, roots[association_index(m)]);
      c.parent = parent;
      u.stop.candidates.push_back(std::move(c));
    }
  };
  if (prev == nullptr) {
    for (int a = 0; a < 6; ++a) {
      const auto t = Clock::now();
      PavedSet set = pave_association(ctx, kAssociations[a], range, nullptr, o, budget, stats);
      *paving_ms += ms_since(t);
      add(kAssociations[a], set, -1);
      // The cross-check of the guarantee: every exact root inside the range box is covered.
      for (const auto& root : roots[a]) {
        bool in_range = true;
        for (int k = 0; k < 3; ++k) in_range = in_range && range[k].interior_contains(root[k]);
        if (!in_range) continue;
        bool covered = false;
        for (const auto& comp : set.components) covered = covered || holds_point(set.paving, comp, root);
        if (!covered && !set.incomplete) ++stats->uncovered_roots;
      }
    }
  } else {
    const Scene& scene = *ctx.scene;
    const Interval delta = locate_detail::odometry_interval(*scene.stops[ctx.stop].odometry, scene.odometry_error);
    const Interval alpha = decimal_bound(scene.model_noise);
    for (std::size_t ci = 0; ci < prev->candidates.size() && !u.incomplete; ++ci) {
      const Candidate& cand = prev->candidates[ci];
      // x-components of beacon k's direction at the previous stop.
      std::array<Interval, 3> c;
      for (int k = 0; k < 3; ++k) {
        const DirectionBox& d = prev_ctx->intervals.directions[cand.association[k]];
        c[k] = cos(d.elevation) * cos(d.azimuth);
      }
      // The previous candidate's boxes (kept internally even without keep_boxes).
      std::vector<Box3> predicted;
      predicted.reserve(cand.box_list.size());
      Box3 h = Box3::empty();
      for (const RBox& b : cand.box_list) {
        const Box3 p = locate_detail::predict(Box3(b), c, delta, alpha);
        predicted.push_back(p);
        h = hull(h, p);
      }
      // The range bounds the initial box only (Bouvet & Garcia 2001, eq. 12): later
      // stops keep every predicted distance, however near a beacon.
      if (h.is_empty()) continue;
      if (options.prediction == Prediction::kHull) predicted.assign(1, h);
      std::vector<Association> next_assocs;
      if (scene.tracked) {
        next_assocs.push_back(cand.association);
      } else {
        next_assocs.assign(kAssociations.begin(), kAssociations.end());
      }
      for (const Association& m : next_assocs) {
        const auto t = Clock::now();
        PavedSet set = pave_association(ctx, m, h, &predicted, o, budget, stats);
        *paving_ms += ms_since(t);
        add(m, set, static_cast<int>(ci));
        if (u.incomplete) break;
      }
    }
  }
  u.stop.planar = level_with_beacons(ctx);
  if (u.stop.planar) u.stop.planar_fixes = planar_fixes(ctx);
  return u;
}

// "empty" is a statement the user acts on: before it is reported, the stop is
// paved again with the natural inclusion function (bisect), which shares no
// code with the contractor beyond the interval core. Boxes it finds replace
// the empty result and are counted in stats.empty_overturned (a disagreement:
// always 0 unless the fast method lost a solution).
void recheck_if_empty(const StopContext& ctx, const StopContext* prev_ctx, const StopResult* prev,
                      const Box3& range, const LocateOptions& options, Budget* budget,
                      LocateStats* stats, double* paving_ms, StopUpdate* update) {
  if (update->incomplete || !update->stop.candidates.empty()) return;
  if (options.method == PavingMethod::kBisect) return;
  ++stats->empty_rechecked;
  StopUpdate again = update_stop(ctx, prev_ctx, prev, range, options, PavingMethod::kBisect, budget,
                                 stats, paving_ms);
  if (again.incomplete) {
    again.why += " while checking with bisect that the stop has no solution";
  } else if (!again.stop.candidates.empty()) {
    ++stats->empty_overturned;
  }
  *update = std::move(again);
}

}  // namespace

LocateResult locate(const Scene& scene, const LocateOptions& options) {
  const auto start = Clock::now();
  validate(scene);
  if (const std::string why = options.invalid_reason(); !why.empty()) {
    throw InvalidInput("options", why);
  }
  LocateResult result;
  Budget budget(options, start);
  double paving_ms = 0.0;
  const Box3 range = locate_detail::range_box(scene);

  // Stop 0: the six associations over the range box; later stops: each
  // candidate predicted through the odometry, updated with the new
  // measurements, until one candidate remains.
  StopContext ctx = stop_context(scene, 0);
  StopUpdate update = update_stop(ctx, nullptr, nullptr, range, options, options.method, &budget,
                                  &result.stats, &paving_ms);
  recheck_if_empty(ctx, nullptr, nullptr, range, options, &budget, &result.stats, &paving_ms, &update);
  bool incomplete = update.incomplete;
  std::string why = update.why;
  result.stops.push_back(std::move(update.stop));
  int stop = 1;
  for (; !incomplete && stop < static_cast<int>(scene.stops.size()); ++stop) {
    const StopResult& prev = result.stops.back();
    if (prev.candidates.empty()) break;
    if (prev.candidates.size() == 1 && !options.all_stops) break;
    const StopContext prev_ctx = ctx;
    ctx = stop_context(scene, stop);
    update = update_stop(ctx, &prev_ctx, &prev, range, options, options.method, &budget, &result.stats,
                         &paving_ms);
    recheck_if_empty(ctx, &prev_ctx, &prev, range, options, &budget, &result.stats, &paving_ms, &update);
    if (update.incomplete) {
      // A limit cut this stop short: its candidates would not be a superset.
      // Report the stops before it, which are complete.
      incomplete = true;
      why = update.why + " during stop " + std::to_string(stop) + " (not reported)";
      break;
    }
    result.stops.push_back(std::move(update.stop));
  }

  // Certificates for the first and the last reported stop (the ones a user
  // acts on); stops in between say "not_checked". At later stops a solution
  // proven in an inflated box may be inconsistent with the history, so there
  // "proven" means at most one hypothesis in the candidate (docs/locate.md);
  // the inflation then only needs r > 0.
  const int last_stop = static_cast<int>(result.stops.size()) - 1;
  certify(stop_context(scene, 0), range, &result.stops[0].candidates);
  if (last_stop > 0) {
    certify(stop_context(scene, last_stop),
            Box3::filled(Interval(std::numeric_limits<double>::min(), detail::kInf)),
            &result.stops[last_stop].candidates);
  }
  const StopResult& last = result.stops.back();
  if (incomplete) {
    result.status = LocateStatus::kIncomplete;
    result.message = why + "; the candidates of the stops listed (0 to " + std::to_string(last_stop) +
                     ") are guaranteed supersets";
  } else if (last.candidates.empty()) {
    result.status = LocateStatus::kEmpty;
    result.message = "no pose is consistent with the data at stop " + std::to_string(last_stop) +
                     ": the measurements" + (last_stop > 0 ? " or the odometry" : "") +
                     " contradict the stated error bounds";
  } else if (last.candidates.size() == 1) {
    result.status = LocateStatus::kUnique;
    result.pose = last.candidates[0].pose;
    result.pose_stop = last_stop;
    if (!last.candidates[0].newton_converged) {
      result.message = "Newton-Raphson did not converge inside the candidate; the pose is that of its centre";
    }
  } else {
    result.status = LocateStatus::kAmbiguous;
  }
  if (!options.keep_boxes) {
    for (auto& s : result.stops)
      for (auto& c : s.candidates) c.box_list.clear(), c.box_list.shrink_to_fit();
  }
  result.stats.paving_ms = paving_ms;
  result.stats.total_ms = ms_since(start);
  return result;
}

}  // namespace setloc
