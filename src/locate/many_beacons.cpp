#include "many_beacons.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <new>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "budget.hpp"
#include "lazy_table.hpp"
#include "prediction.hpp"
#include "setloc/locate/certificate.hpp"
#include "setloc/locate/distance_set.hpp"
#include "setloc/locate/enclosure.hpp"
#include "setloc/locate/pose.hpp"
#include "setloc/locate/target_error.hpp"
#include "sivia/components.hpp"
#include "sivia/paver.hpp"
#include "sivia/separator.hpp"

namespace setloc::locate_detail {
namespace {

std::vector<std::array<int, 3>> greedy_base_triples(int m, int q);
std::vector<std::array<int, 3>> connected_triples(int p, int q);
std::vector<std::array<int, 3>> closing_triples(int p, int q);

// The measurements of a triple as a bit mask.
unsigned triple_mask(const std::array<int, 3>& t) {
  return (1u << t[0]) | (1u << t[1]) | (1u << t[2]);
}

// Every triple i < j < k of the first p measurements, in lexicographic order.
std::vector<std::array<int, 3>> all_triples(int p) {
  std::vector<std::array<int, 3>> all;
  for (int i = 0; i < p; ++i)
    for (int j = i + 1; j < p; ++j)
      for (int k = j + 1; k < p; ++k) all.push_back({i, j, k});
  return all;
}

using Clock = std::chrono::steady_clock;

// One stop's measurements and the beacons as intervals, shared by every base.
struct StopData {
  const Scene* scene = nullptr;
  const BeaconLines* lines = nullptr;  // of the scene's beacons: collinear triples are no base
  int stop = 0;
  int m = 0;  // measurements
  int n = 0;  // beacons
  std::vector<DirectionBox> directions;
  std::vector<IVector3> units;    // unit vectors of the direction boxes
  std::vector<IVector3> beacons;  // each coordinate within its beacon_error
  std::vector<Interval> a;        // 2 cos between measurements i and j: a[i * m + j]
  std::vector<Interval> d2;       // squared distance of beacons k and l: d2[k * n + l]
  // Where the distance to each beacon may be if it is matched: the range at stop 0; later,
  // from the previous stop's candidates moved through the odometry (the range bounds stop 0 only).
  std::vector<Interval> reach;
  int need = 0;  // measurements beyond the base that must be of beacons
};

StopData stop_data(const Scene& scene, const BeaconLines& lines, int stop,
                   const std::vector<std::vector<Interval>>* predicted) {
  StopData d;
  d.scene = &scene;
  d.lines = &lines;
  d.stop = stop;
  const Stop& st = scene.stops[stop];
  d.m = static_cast<int>(st.measurements.size());
  d.n = static_cast<int>(scene.beacons.size());
  const AngleBounds bounds = angle_bounds(scene);
  for (const Direction& dir : st.measurements) {
    d.directions.push_back(direction_box(dir, scene.angles, bounds));
    d.units.push_back(unit_vector(d.directions.back()));
  }
  d.a.assign(static_cast<std::size_t>(d.m * d.m), Interval(2.0));
  for (int i = 0; i < d.m; ++i) {
    for (int j = i + 1; j < d.m; ++j) {
      d.a[i * d.m + j] = d.a[j * d.m + i] = two_cos_between(d.directions[i], d.directions[j]);
    }
  }
  for (int k = 0; k < d.n; ++k) {
    IVector3 b = decimal_vector(scene.beacons[k]);
    if (scene.beacon_error_at(k) != 0.0)
      b = b + IVector3::Constant(decimal_bound(scene.beacon_error_at(k)));
    d.beacons.push_back(b);
  }
  d.d2.assign(static_cast<std::size_t>(d.n * d.n), Interval(0.0));
  for (int k = 0; k < d.n; ++k) {
    for (int l = k + 1; l < d.n; ++l) {
      d.d2[k * d.n + l] = d.d2[l * d.n + k] = squared_norm(IVector3(d.beacons[k] - d.beacons[l]));
    }
  }
  const Interval range(decimal(scene.range_min).lo(), decimal(scene.range_max).hi());
  d.reach.assign(static_cast<std::size_t>(d.n), predicted ? Interval::empty() : range);
  if (predicted) {
    for (const std::vector<Interval>& reach : *predicted)
      for (int k = 0; k < d.n; ++k) d.reach[k] = hull(d.reach[k], reach[k]);
  }
  d.need = std::max(0, d.m - scene.outliers - 3);
  return d;
}

// A pose enclosure's view of beacon k: whether measurement j may be its direction, for some pose
// in the enclosure (false: proven not). Beacon k in the sensor frame is w = R^T (B_k - C); its
// direction w / |w| lies in the measurement's unit-vector box (each component within the target
// angle of it with target_error) and |w| within the range (a matched beacon's distance).
bool may_see(const StopData& d, const PoseEnclosure& e, int j, int k) {
  const IVector3 w = e.world_R_sensor.transpose() * IVector3(d.beacons[k] - e.sensor_position);
  const Interval r2 = squared_norm(w);
  const Interval r = sqrt(r2);
  if (r.lo() > d.reach[k].hi() || r.hi() < d.reach[k].lo()) return false;
  if (!(r2.lo() > 0.0)) return true;  // the beacon may be at the sensor: decide nothing
  double t = 0.0;
  if (d.scene->target_error != 0.0) t = target_angle(d.scene->target_error, r);
  for (int c = 0; c < 3; ++c) {
    Interval u = w[c] / r;
    if (t != 0.0) u = u + Interval(-t, t);
    if (u.hi() < d.units[j][c].lo() || d.units[j][c].hi() < u.lo()) return false;
  }
  return true;
}

// The measurements beyond the base and, for each, the beacons beyond the base it may be of.
struct Compatibility {
  std::vector<int> measurements;          // beyond the base, ascending
  std::vector<std::vector<int>> beacons;  // per measurement
};

// One base: beacons k (ascending) and measurements t (ascending) of the stop, and an
// association of the base's scene.
struct Base {
  std::array<int, 3> k;
  std::array<int, 3> t;
  Association assoc;  // beacon k[i] is measurement t[assoc[i]]
  std::vector<int> other_measurements;
  std::vector<int> other_beacons;
};

// [a] of a pair of measurements taken as beacons k and l, within [-2, 2], with target_error each
// direction within its target angle (from the nearest distance the reach allows) of the measured.
Interval widened_for_targets(const StopData& d, const Interval& a, int k, int l) {
  const Interval in = intersect(a, Interval(-2.0, 2.0));
  if (d.scene->target_error == 0.0) return in;
  const double t = (Interval(target_angle(d.scene->target_error, d.reach[k])) +
                    target_angle(d.scene->target_error, d.reach[l]))
                       .hi();
  return intersect(widen_two_cos(in, t), Interval(-2.0, 2.0));
}

// The projections of eq. 4 that pairwise_possible() takes for one base: for each of its other
// measurements j, base beacon K_i (seen as measurement t_i) and other beacon k, the constraint
// a(j, t_i), d(K_i, k)^2 (with target_error, a widened by both directions' target angles, as in
// the pair table). Each is built when first needed and kept for the base's later boxes, from
// whichever thread of the paving needs it (lazy_table.hpp; a projection is a function of its
// constraint).
class PairProjections {
 public:
  PairProjections(const StopData& d, const Base& b)
      : d_(&d),
        b_(&b),
        beacons_(b.other_beacons.size()),
        table_(b.other_measurements.size() * 3 * beacons_) {}

  // Of the base's o-th other measurement, base beacon i and kb-th other beacon; *scratch holds
  // it when another thread is building the kept one.
  const DistanceProjection& at(std::size_t o, int i, std::size_t kb,
                               DistanceProjection* scratch) const {
    const auto build = [&] {
      const int j = b_->other_measurements[o];
      const int t = b_->t[b_->assoc[i]];
      const int k = b_->other_beacons[kb];
      return DistanceProjection({widened_for_targets(*d_, d_->a[j * d_->m + t], b_->k[i], k),
                                 d_->d2[b_->k[i] * d_->n + k]});
    };
    return table_.get((o * 3 + static_cast<std::size_t>(i)) * beacons_ + kb, build, scratch);
  }

 private:
  const StopData* d_;
  const Base* b_;
  std::size_t beacons_;
  LazyTable<DistanceProjection> table_;
};

// Whether the base's o-th other measurement j may be of its kb-th other beacon k, for the base's
// distances in [r], without the pose: for each base beacon K_i, seen as measurement t_i, the
// distance r_k must satisfy d(K_i, k)^2 = r_i^2 + r_k^2 - a(j, t_i) r_i r_k (eq. 4 for the pair)
// for some r_i in [r_i], within the range; the three projections of [range] must meet (false:
// proven not).
bool pairwise_possible(const StopData& d, const Base& b, const PairProjections& p,
                       const DistanceBox& r, std::size_t o, std::size_t kb) {
  Interval rk = d.reach[b.other_beacons[kb]];
  DistanceProjection scratch;
  for (int i = 0; i < 3 && !rk.is_empty(); ++i) {
    // The projection needs r > 0 on both sides: near a beacon it decides nothing.
    if (!(rk.lo() > 0.0) || !(r[i].lo() > 0.0)) continue;
    rk = p.at(o, i, kb, &scratch)(rk, r[i]);
  }
  return !rk.is_empty();
}

// Whether the base's o-th other measurement may be of its kb-th other beacon, over the box and
// its pose enclosure.
bool may_be(const StopData& d, const Base& b, const PairProjections& p, const DistanceBox& r,
            const PoseEnclosure& e, std::size_t o, std::size_t kb) {
  return pairwise_possible(d, b, p, r, o, kb) &&
         may_see(d, e, b.other_measurements[o], b.other_beacons[kb]);
}

// Rows already scanned up to their first compatible beacon (WitnessTest): kNotScanned, kNone, or
// the index of that beacon among the base's other beacons.
constexpr int kNotScanned = -2, kNone = -1;

Compatibility compatibility(const StopData& d, const Base& b, const PairProjections& p,
                            const DistanceBox& r, const PoseEnclosure& e,
                            const std::vector<int>* scanned = nullptr) {
  Compatibility c;
  c.measurements = b.other_measurements;
  c.beacons.resize(c.measurements.size());
  for (std::size_t o = 0; o < c.measurements.size(); ++o) {
    std::size_t kb = 0;
    if (scanned && (*scanned)[o] != kNotScanned) {
      if ((*scanned)[o] == kNone) continue;
      kb = static_cast<std::size_t>((*scanned)[o]);
      c.beacons[o].push_back(b.other_beacons[kb++]);
    }
    for (; kb < b.other_beacons.size(); ++kb)
      if (may_be(d, b, p, r, e, o, kb)) c.beacons[o].push_back(b.other_beacons[kb]);
  }
  return c;
}

// Maximum matching of measurements to distinct beacons over compatibility (augmenting paths).
int max_matching(const Compatibility& c, int n) {
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  int matched = 0;
  for (std::size_t i = 0; i < c.measurements.size(); ++i) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    auto augment = [&](auto&& self, std::size_t m) -> bool {
      for (const int k : c.beacons[m]) {
        if (seen[k]) continue;
        seen[k] = 1;
        if (owner[k] < 0 || self(self, static_cast<std::size_t>(owner[k]))) {
          owner[k] = static_cast<int>(m);
          return true;
        }
      }
      return false;
    };
    if (augment(augment, i)) ++matched;
  }
  return matched;
}

// The inclusion test of the base's other measurements: a box of the base's distances is outside
// when, for every pose its enclosure holds, fewer than `need` of the other measurements can be of
// distinct other beacons (a maximum matching over what the enclosure allows).
class WitnessTest {
 public:
  WitnessTest(const StopData& d, const Base& b, const PairProjections& p, const EnclosureFrames& f,
              const std::array<DirectionBox, 3>& dirs)
      : d_(&d), b_(&b), p_(&p), f_(&f), dirs_(&dirs) {}
  sivia::Verdict test(const DistanceBox& r) const {
    // A wide box's enclosure allows nearly every direction: the test pays on narrower boxes.
    constexpr double kWide = 25.0;  // metres
    if (r[0].width() > kWide || r[1].width() > kWide || r[2].width() > kWide)
      return sivia::Verdict::kUnknown;
    const PoseEnclosure e = enclose_pose(*f_, *dirs_, b_->assoc, r);
    if (e.sensor_position[0].is_empty()) return sivia::Verdict::kOutside;  // proven: no pose
    // Cheap first: enough measurements with some beacon at all, each stopping at its first (the
    // full table below resumes each row after the beacon found, and skips a row found empty).
    int some = 0;
    const std::size_t others = b_->other_measurements.size();
    std::vector<int> scanned(others, kNotScanned);
    for (std::size_t i = 0; i < others && some < d_->need; ++i) {
      if (static_cast<int>(others - i) + some < d_->need) break;
      scanned[i] = kNone;
      for (std::size_t kb = 0; kb < b_->other_beacons.size(); ++kb) {
        if (may_be(*d_, *b_, *p_, r, e, i, kb)) {
          scanned[i] = static_cast<int>(kb);
          ++some;
          break;
        }
      }
    }
    if (some < d_->need) return sivia::Verdict::kOutside;
    if (d_->need > 1 &&
        max_matching(compatibility(*d_, *b_, *p_, r, e, &scanned), d_->n) < d_->need)
      return sivia::Verdict::kOutside;
    return sivia::Verdict::kUnknown;
  }

 private:
  const StopData* d_;
  const Base* b_;
  const PairProjections* p_;
  const EnclosureFrames* f_;
  const std::array<DirectionBox, 3>* dirs_;
};

// The extensions of the base over one box that no other extension contains: a beacon (or -1,
// spurious) for each other measurement, injective, at most q spurious in all, and no spurious
// measurement left with a compatible beacon no one takes (such an extension is not maximal).
// False when there are more than `limit` (out is then incomplete).
bool maximal_extensions(const Compatibility& c, int q, std::size_t limit,
                        std::vector<std::vector<int>>* out) {
  out->clear();
  const std::size_t m = c.measurements.size();
  std::vector<int> sigma(m, -1);
  std::vector<int> used;
  auto rec = [&](auto&& self, std::size_t i, int spurious) -> void {
    if (out->size() > limit) return;
    if (i == m) {
      for (std::size_t j = 0; j < m; ++j) {
        if (sigma[j] >= 0) continue;
        for (const int k : c.beacons[j])
          if (std::find(used.begin(), used.end(), k) == used.end()) return;  // not maximal
      }
      out->push_back(sigma);
      return;
    }
    for (const int k : c.beacons[i]) {
      if (std::find(used.begin(), used.end(), k) != used.end()) continue;
      sigma[i] = k;
      used.push_back(k);
      self(self, i + 1, spurious);
      used.pop_back();
      sigma[i] = -1;
    }
    if (spurious < q) self(self, i + 1, spurious + 1);
  };
  rec(rec, 0, 0);
  return out->size() <= limit;
}

// The boxes of one base's component that share a maximal extension, with what each box's
// enclosure says.
struct Part {
  Base base;
  std::vector<DistanceBox> boxes;
  std::vector<PoseEnclosure> enclosures;  // per box
};

// Every box of a stop, grouped by the full matching its part gives (beacon -> measurement).
struct StopParts {
  std::map<std::vector<int>, std::vector<Part>> by_matching;
  bool incomplete = false;
  std::string why;
};

// Beyond this many matchings of one box's other measurements the stop is incomplete.
constexpr std::size_t kMaxExtensions = 4096;
// Boxes kept with their matchings and enclosures, whole stop: beyond, incomplete (the memory
// this bounds is measured in docs/locate.md).
constexpr std::size_t kMaxStoredBoxes = 200'000;

// The pairs of the base triples, one projection each, computed when first needed: where the
// distance to beacon k may be when measurement i is of k and measurement j of l, over the reach
// of both (the exact projection of eq. 4 for the pair; empty: the pair is out of reach).
class PairTable {
 public:
  // Measurement i among the first `first` (the base triples'), j among all.
  PairTable(const StopData& d, int first) : d_(&d) {
    const std::size_t size = static_cast<std::size_t>(first * d.m * d.n * d.n);
    value_.resize(size);
    known_.assign(size, 0);
  }
  const Interval& get(int i, int j, int k, int l) {
    const std::size_t at = static_cast<std::size_t>(((i * d_->m + j) * d_->n + k) * d_->n + l);
    if (!known_[at]) {
      known_[at] = 1;
      value_[at] = project(i, j, k, l);
    }
    return value_[at];
  }

 private:
  Interval project(int i, int j, int k, int l) const {
    const StopData& d = *d_;
    const Interval& rk = d.reach[k];
    const Interval& rl = d.reach[l];
    if (!(rk.lo() > 0.0) || !(rl.lo() > 0.0)) return rk;  // next to a beacon: decide nothing
    const Interval a = widened_for_targets(d, d.a[i * d.m + j], k, l);
    return project_distance_fast(rk, rl, DistanceConstraint{a, d.d2[k * d.n + l]});
  }

  const StopData* d_;
  std::vector<Interval> value_;
  std::vector<char> known_;
};

template <class Sep>
sivia::Paving<3> pave_base(const Sep& set, const StopData& d, const WitnessTest& witness,
                           const DistanceBox& x0, const sivia::PaverOptions& po) {
  if (d.need == 0) return sivia::pave_separated(set, x0, po);
  return sivia::pave_separated(sivia::intersection<3>(set, sivia::test_only<3>(witness)), x0, po);
}

// Every base of the stop paved, each box's maximal extensions found.
StopParts search_stop(const Scene& scene, const StopData& d, const LocateOptions& options,
                      PavingMethod method, Budget* budget, LocateStats* stats) {
  StopParts out;
  // Beacons on one line are no base: no frame, and poses seen from them alone are not isolated.
  const auto triples = base_triples(d.m, scene.outliers, d.lines->longest(), d.lines->layout());
  std::vector<std::vector<int>> extensions;
  std::size_t stored = 0;  // boxes kept, once per matching
  std::size_t kept = 0;    // boxes kept, once each
  PairTable pairs(d, d.m);
  LocateProgress progress{d.stop, static_cast<int>(scene.stops.size()), 0,
                          static_cast<std::size_t>(d.n) * (d.n - 1) * (d.n - 2) / 6};
  for (int k0 = 0; k0 < d.n && !out.incomplete; ++k0) {
    for (int k1 = k0 + 1; k1 < d.n && !out.incomplete; ++k1) {
      for (int k2 = k1 + 1; k2 < d.n && !out.incomplete; ++k2) {
        if (options.progress) options.progress(progress);
        ++progress.done;
        if (d.lines->collinear(k0, k1, k2)) continue;
        const std::array<int, 3> k = {k0, k1, k2};
        std::optional<EnclosureFrames> frames;  // of the beacon triple, built when first needed
        DistanceBox x0;
        for (int i = 0; i < 3; ++i) x0[i] = d.reach[k[i]];
        if (x0.is_empty()) continue;
        for (const auto& t : triples) {
          if (const char* limit = budget->exhausted()) {
            out.incomplete = true;
            out.why = limit;
            break;
          }
          Base base;
          base.k = k;
          base.t = t;
          for (int j = 0; j < d.m; ++j)
            if (j != t[0] && j != t[1] && j != t[2]) base.other_measurements.push_back(j);
          for (int l = 0; l < d.n; ++l)
            if (l != k0 && l != k1 && l != k2) base.other_beacons.push_back(l);
          const std::array<DirectionBox, 3> directions = {d.directions[t[0]], d.directions[t[1]],
                                                          d.directions[t[2]]};
          IVector3 d2;
          for (int p = 0; p < 3; ++p)
            d2[p] = d.d2[k[kBeaconPairs[p][0]] * d.n + k[kBeaconPairs[p][1]]];
          for (const Association& assoc : kAssociations) {
            base.assoc = assoc;
            // The geometry first: each beacon's distance where both of its pairs can show their
            // measured angles (the pair table), within its reach.
            IVector3 a;
            for (int p = 0; p < 3; ++p)
              a[p] = d.a[t[assoc[kBeaconPairs[p][0]]] * d.m + t[assoc[kBeaconPairs[p][1]]]];
            // bisect, the check of an empty stop, shares no projection with the contract method:
            // it takes the closed-form reachability of each pair instead (stop 0).
            DistanceBox start = x0;
            if (method == PavingMethod::kBisect) {
              for (int p = 0; p < 3 && d.stop == 0; ++p) {
                if (!pair_reachable(
                        widened_for_targets(d, a[p], k[kBeaconPairs[p][0]], k[kBeaconPairs[p][1]]),
                        d2[p], scene.range_min, scene.range_max)) {
                  start = DistanceBox::empty();
                }
              }
            } else {
              for (int i = 0; i < 3 && !start.is_empty(); ++i) {
                for (int o = 1; o < 3; ++o) {
                  const int j = (i + o) % 3;
                  start[i] = intersect(start[i], pairs.get(t[assoc[i]], t[assoc[j]], k[i], k[j]));
                }
              }
            }
            // And the other measurements: enough of them must have a beacon whose pairs with the
            // three base beacons allow a distance to each within the box.
            if (!start.is_empty() && d.need > 0 && method != PavingMethod::kBisect) {
              int witnesses = 0;
              const std::size_t others = base.other_measurements.size();
              for (std::size_t o = 0; o < others && witnesses < d.need; ++o) {
                if (static_cast<int>(others - o) + witnesses < d.need) break;
                const int j = base.other_measurements[o];
                for (const int l : base.other_beacons) {
                  bool fits = true;
                  for (int i = 0; i < 3 && fits; ++i) {
                    fits = start[i].intersects(pairs.get(t[assoc[i]], j, k[i], l)) ||
                           !(start[i].lo() > 0.0);
                  }
                  if (fits) {
                    ++witnesses;
                    break;
                  }
                }
              }
              if (witnesses < d.need) start = DistanceBox::empty();
            }
            if (start.is_empty()) {
              ++stats->bases_pruned;
              continue;
            }
            const DistanceSet set(a, d2);
            if (method == PavingMethod::kContract && scene.target_error == 0.0) {
              // The paving's first evaluation, before anything else is built for the base.
              DistanceBox root = start;
              const sivia::Verdict v = set.separate(root);
              if (v == sivia::Verdict::kOutside || root.is_empty()) {
                ++stats->boxes_evaluated;
                ++stats->bases_refuted;
                budget->spend(1);
                continue;
              }
            }
            if (!frames) {
              frames = enclosure_frames({scene.beacons[k0], scene.beacons[k1], scene.beacons[k2]},
                                        scene.sensor_in_vehicle,
                                        {{scene.beacon_error_at(k0), scene.beacon_error_at(k1),
                                          scene.beacon_error_at(k2)},
                                         scene.target_error});
            }
            const PairProjections projections(d, base);
            const WitnessTest witness(d, base, projections, *frames, directions);
            const sivia::PaverOptions po = budget->paver_options(options, method);
            const sivia::Paving<3> paving = counted_paving(
                [&]() -> sivia::Paving<3> {
                  if (scene.target_error != 0.0) {
                    const TargetDistanceSet target(a, d2, scene.target_error);
                    if (method == PavingMethod::kBisect)
                      return pave_base(sivia::test_only<3>(TargetNaturalTest(target)), d, witness,
                                       start, po);
                    return pave_base(target, d, witness, start, po);
                  }
                  if (method == PavingMethod::kBisect)
                    return pave_base(sivia::test_only<3>(NaturalDistanceTest(set)), d, witness,
                                     start, po);
                  if (method == PavingMethod::kHc4) {
                    const sivia::Hc4<3> hc4 = distance_hc4(set);
                    return pave_base(sivia::separator<3>(hc4, hc4), d, witness, start, po);
                  }
                  return pave_base(set, d, witness, start, po);
                },
                budget, stats);
            ++stats->bases_paved;
            if (paving.stats.incomplete()) {
              out.incomplete = true;
              out.why = sivia::why_incomplete(paving.stats.termination);
            }
            std::vector<sivia::Component<3>> components;
            sivia::connected_components(paving, &components);
            for (const auto& comp : components) {
              std::map<std::vector<int>, Part> parts;  // by extension
              for (const std::uint32_t bi : comp.members) {
                const DistanceBox& box = paving.box(bi).box;
                const PoseEnclosure e = enclose_pose(*frames, directions, assoc, box);
                // Empty only when proven (enclosure.hpp): the box holds no pose of the base.
                if (e.sensor_position[0].is_empty()) continue;
                if (!maximal_extensions(compatibility(d, base, projections, box, e), scene.outliers,
                                        kMaxExtensions, &extensions)) {
                  out.incomplete = true;
                  out.why = "a box has more than " + std::to_string(kMaxExtensions) +
                            " matchings of the other measurements";
                  break;
                }
                stored += extensions.size();
                kept += !extensions.empty();
                if (stored > std::min<std::size_t>(options.max_boxes, kMaxStoredBoxes)) {
                  // How many matchings a box has says why: many when the measurements fit many
                  // beacons each (a wide target_error or angle bound, beacons close in direction).
                  out.incomplete = true;
                  out.why =
                      "the limit on boxes kept with their matchings (" +
                      std::to_string(std::min<std::size_t>(options.max_boxes, kMaxStoredBoxes)) +
                      ") was reached (" + std::to_string(kept) + " boxes, " +
                      std::to_string((stored + kept / 2) / std::max<std::size_t>(kept, 1)) +
                      " matchings each on average)";
                  break;
                }
                for (const auto& sigma : extensions) {
                  Part& part = parts[sigma];
                  part.base = base;
                  part.boxes.push_back(box);
                  part.enclosures.push_back(e);
                }
              }
              for (auto& [sigma, part] : parts) {
                std::vector<int> matching(static_cast<std::size_t>(d.n), -1);
                for (int i = 0; i < 3; ++i) matching[k[i]] = t[assoc[i]];
                for (std::size_t i = 0; i < sigma.size(); ++i)
                  if (sigma[i] >= 0) matching[sigma[i]] = base.other_measurements[i];
                out.by_matching[matching].push_back(std::move(part));
              }
            }
            if (out.incomplete) break;
          }
          if (out.incomplete) break;
        }
      }
    }
  }
  return out;
}

// Where the sensor of a candidate may be after a straight move of [delta] along its xS axis with
// a drift of at most alpha: C + [delta] R e_x + [-alpha, alpha]^3, over the hull of its boxes.
struct Prediction {
  IVector3 sensor;
  std::vector<Interval> reach;  // the distance to every beacon from there
};

Prediction predict_sensor(const Scene& scene, const Candidate& c, const Interval& delta,
                          const Interval& alpha) {
  Prediction p;
  const Interval drift(-alpha.hi(), alpha.hi());
  bool bounded = true;
  for (int i = 0; i < 3; ++i) {
    p.sensor[i] = c.enclosure.sensor_position[i] + delta * c.enclosure.world_R_sensor(i, 0) + drift;
    // An enclosure that came out NaN or unbounded (a degenerate island) bounds nothing here.
    if (!(p.sensor[i].lo() <= p.sensor[i].hi()))
      p.sensor[i] = Interval(-detail::kInf, detail::kInf);
    bounded = bounded && std::isfinite(p.sensor[i].lo()) && std::isfinite(p.sensor[i].hi());
  }
  const int n = static_cast<int>(scene.beacons.size());
  p.reach.resize(static_cast<std::size_t>(n));
  // The sensor moves by at most |delta| + alpha in length.
  const Interval move = Interval(0.0, std::max(std::fabs(delta.lo()), std::fabs(delta.hi()))) +
                        Interval(0.0, alpha.hi());
  for (int k = 0; k < n; ++k) {
    if (bounded) {
      const IVector3 b = decimal_vector(scene.beacons[k]) +
                         IVector3::Constant(decimal_bound(scene.beacon_error_at(k)));
      const Interval r = sqrt(squared_norm(IVector3(b - p.sensor)));
      p.reach[k] = Interval(std::max(0.0, r.lo()), r.hi());
      continue;
    }
    // Else by the triangle inequality from the base beacons' distances, which are bounded:
    // |r_k - r_i| <= |B_k - B_i| + the beacons' errors, then the move. The distances over
    // every part of the candidate, not the base part's r_hull alone: the truth may lie in a part
    // paved on another base triple.
    Interval r(0.0, detail::kInf);
    for (int i = 0; i < 3; ++i) {
      const int bi = c.base_beacons[i];
      const Interval e =
          decimal_bound(scene.beacon_error_at(k)) + decimal_bound(scene.beacon_error_at(bi));
      const Interval d = sqrt(squared_norm(IVector3(decimal_vector(scene.beacons[k]) -
                                                    decimal_vector(scene.beacons[bi])))) +
                         Interval(0.0, 2.0 * e.hi());
      const Interval ri = c.distances[static_cast<std::size_t>(bi)];
      if (!(ri.lo() <= ri.hi()) || !(ri.hi() < detail::kInf)) continue;  // empty, NaN, unbounded
      const double hi = (Interval(ri.hi()) + d.hi() + move.hi()).hi();
      const double lo = (Interval(ri.lo()) - d.hi() - move.hi()).lo();
      r = intersect(r, Interval(std::max(0.0, lo), hi));
    }
    p.reach[k] = r;
  }
  return p;
}

bool meets(const IVector3& a, const IVector3& b) {
  for (int i = 0; i < 3; ++i)
    if (a[i].hi() < b[i].lo() || b[i].hi() < a[i].lo()) return false;
  return true;
}

// A candidate from the parts that share a matching: hulls over every box, the pose by
// Newton-Raphson on the first part's base.
Candidate make_candidate(const Scene& scene, const StopData& d, const std::vector<int>& matching,
                         const std::vector<Part>& parts, const LocateOptions& options) {
  Candidate c;
  c.matching = matching;
  std::vector<char> used(static_cast<std::size_t>(d.m), 0);
  for (const int m : matching)
    if (m >= 0) used[m] = 1;
  for (int j = 0; j < d.m; ++j)
    if (!used[j]) c.spurious.push_back(j);
  c.distances.assign(static_cast<std::size_t>(d.n), Interval::empty());
  bool first_enclosure = true;
  const Part& base_part = parts.front();
  c.base_beacons = base_part.base.k;
  c.base_measurements = base_part.base.t;
  c.association = base_part.base.assoc;
  c.r_hull = DistanceBox::empty();
  for (const Part& part : parts) {
    for (std::size_t b = 0; b < part.boxes.size(); ++b) {
      const DistanceBox& box = part.boxes[b];
      const PoseEnclosure& e = part.enclosures[b];
      ++c.boxes;
      c.volume += box.volume();
      c.enclosure = first_enclosure ? e : hull(c.enclosure, e);
      first_enclosure = false;
      if (&part == &base_part) c.r_hull = hull(c.r_hull, box);
      for (int k = 0; k < d.n; ++k) {
        Interval r;
        const auto it = std::find(part.base.k.begin(), part.base.k.end(), k);
        if (it != part.base.k.end()) {
          r = box[static_cast<int>(it - part.base.k.begin())];
        } else {
          r = sqrt(squared_norm(IVector3(d.beacons[k] - e.sensor_position)));
        }
        c.distances[k] = hull(c.distances[k], r);
      }
      if (options.keep_boxes && &part == &base_part) c.box_list.push_back(box);
    }
  }
  // Newton-Raphson on the base's measured (central) angles, from the centre of its hull.
  const Scene sub = triple_scene(scene, d.stop, base_part.base.k, base_part.base.t);
  std::array<Eigen::Vector3d, 3> dirs;
  for (int i = 0; i < 3; ++i) dirs[i] = unit_vector(sub.stops[0].measurements[i]);
  Eigen::Vector3d a, d2;
  for (int p = 0; p < 3; ++p) {
    a[p] =
        2.0 * dirs[c.association[kBeaconPairs[p][0]]].dot(dirs[c.association[kBeaconPairs[p][1]]]);
    d2[p] = (sub.beacons[kBeaconPairs[p][0]] - sub.beacons[kBeaconPairs[p][1]]).squaredNorm();
  }
  const Eigen::Vector3d start(c.r_hull[0].mid(), c.r_hull[1].mid(), c.r_hull[2].mid());
  Eigen::Vector3d r = start;
  if (const auto polished = newton_distances_in(a, d2, start, c.r_hull)) {
    r = *polished;
    c.newton_converged = true;
  }
  const Pose world_T_sensor =
      world_T_sensor_from_distances(beacon_triple(sub), dirs, c.association, r);
  c.world_T_vehicle = world_T_vehicle(world_T_sensor, sub.sensor_in_vehicle);
  c.r = r;
  c.r_all.resize(d.n);
  for (int k = 0; k < d.n; ++k)
    c.r_all[k] = (scene.beacons[k] - world_T_sensor.translation()).norm();
  c.covariance = pose_covariance(sub, 0, c.association, r, options.covariance);
  if (parts.size() == 1) {
    auto ai = stop_intervals(sub.stops[0], sub).for_association(c.association);
    if (scene.target_error != 0.0) ai = target_widened(ai, c.r_hull, scene.target_error);
    c.uniqueness = krawczyk_distances(c.r_hull, ai, squared_beacon_distances(sub));
  }
  return c;
}

}  // namespace

std::vector<std::array<int, 3>> base_triples(int m, int q, int line, BeaconLines::Layout layout) {
  using Layout = BeaconLines::Layout;
  const int first = std::min(m, q + line + 1);
  // 0: the cover of every M - q measurements; 1: lines apart; 2: lines crossing.
  int family = 0;
  if (line >= 3) {
    if (first < q + line + 1 || layout == Layout::kTangled) return all_triples(first);
    family = layout == Layout::kApart ? 1 : 2;
  }
  // Computed once per family and process: the greedy covers below take up to a few hundred ms
  // for 16 measurements.
  static std::mutex mutex;
  static std::map<std::array<int, 3>, std::vector<std::array<int, 3>>> cache;
  const std::array<int, 3> key = {family, family > 0 ? first : m, q};
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = cache.find(key); it != cache.end()) return it->second;
  }
  std::vector<std::array<int, 3>> out = family == 1   ? connected_triples(first, q)
                                        : family == 2 ? closing_triples(first, q)
                                                      : greedy_base_triples(m, q);
  const std::lock_guard<std::mutex> lock(mutex);
  cache.emplace(key, out);
  return out;
}

namespace {

std::vector<std::array<int, 3>> connected_triples(int p, int q) {
  // validate() keeps p <= 16 (masks of p bits, roots in a byte); beyond, every triple.
  if (p > 16) return all_triples(p);
  // For each set S of p - q measurements (its complement a q-set), a union-find over S joined by
  // the family's triples within S; the family is done when each S is one group. A triple within
  // S joins as many groups as its members' distinct roots less one; that only falls as the family
  // grows, so the greedy is lazy: the triple of the largest gain, ties to the lowest index.
  std::vector<unsigned> qsets;
  for (unsigned mask = 0; mask < (1u << p); ++mask)
    if (__builtin_popcount(mask) == q) qsets.push_back(mask);
  const std::vector<std::array<int, 3>> all = all_triples(p);
  std::vector<std::uint8_t> root(qsets.size() * static_cast<std::size_t>(p));  // [S][t]
  for (std::size_t s = 0; s < qsets.size(); ++s)
    for (int t = 0; t < p; ++t) root[s * p + t] = static_cast<std::uint8_t>(t);
  const auto find = [&](std::size_t s, int t) {
    std::uint8_t* r = &root[s * p];
    while (r[t] != t) t = r[t] = r[r[t]];
    return t;
  };
  // Groups to join in all: each S starts with p - q of them.
  std::size_t left = qsets.size() * static_cast<std::size_t>(p - q - 1);
  const auto gain = [&](const std::array<int, 3>& tr, bool take) {
    const unsigned bits = triple_mask(tr);
    std::size_t g = 0;
    for (std::size_t s = 0; s < qsets.size(); ++s) {
      if (qsets[s] & bits) continue;
      int a = find(s, tr[0]), b = find(s, tr[1]), c = find(s, tr[2]);
      const int roots = 1 + (b != a) + (c != a && c != b);
      g += static_cast<std::size_t>(roots - 1);
      if (take && roots > 1) {
        std::uint8_t* r = &root[s * p];
        const int low = std::min(a, std::min(b, c));
        r[a] = r[b] = r[c] = static_cast<std::uint8_t>(low);
      }
    }
    return g;
  };
  // A max-heap of (gain when last computed, -index): the top, its gain recomputed, is taken when
  // it still heads the heap.
  std::vector<std::pair<std::size_t, int>> heap;
  for (int t = 0; t < static_cast<int>(all.size()); ++t) heap.push_back({gain(all[t], false), -t});
  std::make_heap(heap.begin(), heap.end());
  std::vector<std::array<int, 3>> out;
  while (left > 0 && !heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const auto [stored, minus_t] = heap.back();
    heap.pop_back();
    const std::size_t now = gain(all[-minus_t], false);
    if (now == 0) continue;
    if (now < stored && !heap.empty() && std::make_pair(now, minus_t) < heap.front()) {
      heap.push_back({now, minus_t});
      std::push_heap(heap.begin(), heap.end());
      continue;
    }
    left -= gain(all[-minus_t], true);
    out.push_back(all[-minus_t]);
  }
  // Every triple joins every S when p - q >= 3 (the callers' p - q = L + 1 >= 4), so nothing is
  // left; were anything left, every triple would be the family.
  if (left > 0) return all;
  std::sort(out.begin(), out.end());
  return out;
}

// Whether the triples of `family` (masks) within the set `s` close to all of s: sets that share two
// measurements merge, starting from the triples. `sets` is scratch; *work counts the triples
// scanned and the sets compared.
bool closes(const std::vector<unsigned>& family, unsigned s, std::vector<unsigned>* sets,
            std::size_t* work) {
  sets->clear();
  for (const unsigned t : family)
    if ((t & ~s) == 0) sets->push_back(t);
  *work += family.size();
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < sets->size(); ++a) {
      *work += sets->size() - a;
      for (std::size_t b = a + 1; b < sets->size();) {
        if (__builtin_popcount((*sets)[a] & (*sets)[b]) < 2) {
          ++b;
          continue;
        }
        (*sets)[a] |= (*sets)[b];
        (*sets)[b] = sets->back();
        sets->pop_back();
        merged = true;
      }
      if ((*sets)[a] == s) return true;
    }
  }
  return false;
}

std::vector<std::array<int, 3>> closing_triples(int p, int q) {
  // validate() keeps p <= 16 (masks of p bits), and the callers' p - q = L + 1 >= 4 (every triple
  // then closes every S); beyond, every triple.
  if (p > 16 || p - q < 4) return all_triples(p);
  const std::vector<std::array<int, 3>> all = all_triples(p);
  // The sets S: the first p measurements but q.
  std::vector<unsigned> sets_s;
  for (unsigned m = 0; m < (1u << p); ++m)
    if (__builtin_popcount(m) == q) sets_s.push_back(~m & ((1u << p) - 1u));
  std::vector<unsigned> scratch;
  std::size_t work = 0;
  // A family closes every S when it closes each; the S that last failed is tried first.
  const auto closes_every_s = [&](const std::vector<unsigned>& family) {
    for (std::size_t k = 0; k < sets_s.size(); ++k) {
      if (closes(family, sets_s[k], &scratch, &work)) continue;
      std::rotate(sets_s.begin(), sets_s.begin() + static_cast<std::ptrdiff_t>(k),
                  sets_s.begin() + static_cast<std::ptrdiff_t>(k) + 1);
      return false;
    }
    return true;
  };
  // Without a search: pivot pairs that no q measurements all meet (q + 1 disjoint pairs when they
  // fit, else every pair of the first q + 2) and each pivot pair with every other measurement.
  // An S keeps some pivot pair (a, b), and its triples (a, b, k) close to S.
  std::vector<std::array<int, 2>> pivots;
  if (2 * (q + 1) <= p) {
    for (int t = 0; t <= q; ++t) pivots.push_back({2 * t, 2 * t + 1});
  } else {
    for (int a = 0; a < q + 2; ++a)
      for (int b = a + 1; b < q + 2; ++b) pivots.push_back({a, b});
  }
  std::vector<std::array<int, 3>> best;
  for (const auto& [a, b] : pivots)
    for (int k = 0; k < p; ++k)
      if (k != a && k != b) {
        std::array<int, 3> t = {a, b, k};
        std::sort(t.begin(), t.end());
        best.push_back(t);
      }
  std::sort(best.begin(), best.end());
  best.erase(std::unique(best.begin(), best.end()), best.end());
  // Smaller: from every triple, drop each in a seeded order while the rest still close every S,
  // over up to 12 orders. The family closes every S at each step, so the search may stop
  // anywhere: when its work (closes()'s count) reaches kWork, a few milliseconds. The count, not
  // the clock, stops it, so every process finds the same family.
  constexpr std::size_t kWork = 4'000'000;
  std::mt19937_64 rng(0x5e710c);
  for (int order = 0; order < 12 && work < kWork; ++order) {
    std::vector<unsigned> family;
    for (const auto& t : all) family.push_back(triple_mask(t));
    for (std::size_t i = family.size(); i > 1; --i) std::swap(family[i - 1], family[rng() % i]);
    for (std::size_t i = family.size(); i-- > 0 && work < kWork;) {
      const unsigned t = family[i];
      family.erase(family.begin() + static_cast<std::ptrdiff_t>(i));
      if (!closes_every_s(family))
        family.insert(family.begin() + static_cast<std::ptrdiff_t>(i), t);
    }
    if (family.size() >= best.size()) continue;
    best.clear();
    for (const unsigned t : family) {
      std::array<int, 3> tr{};
      for (int k = 0, n = 0; k < p; ++k)
        if ((t >> k) & 1u) tr[n++] = k;
      best.push_back(tr);
    }
    std::sort(best.begin(), best.end());
  }
  return best;
}

std::vector<std::array<int, 3>> greedy_base_triples(int m, int q) {
  // A family holds a triple of every set that leaves out at most q measurements exactly when no
  // q measurements meet all its triples. Greedy set cover over the q-sets (each triple covers
  // the q-sets it avoids), from the triples of the first q + 3 measurements, which always
  // suffice, then among all triples; ties go to the lexicographically first triple.
  q = std::max(0, std::min(q, m - 3));
  std::vector<unsigned> qsets;
  for (unsigned mask = 0; mask < (1u << m); ++mask)
    if (__builtin_popcount(mask) == q) qsets.push_back(mask);
  const std::vector<std::array<int, 3>> all = all_triples(m);
  std::vector<char> covered(qsets.size(), 0);
  std::size_t left = qsets.size();
  std::vector<std::array<int, 3>> out;
  while (left > 0) {
    std::size_t best = 0, best_gain = 0;
    for (std::size_t t = 0; t < all.size(); ++t) {
      const unsigned bits = triple_mask(all[t]);
      std::size_t gain = 0;
      for (std::size_t s = 0; s < qsets.size(); ++s)
        if (!covered[s] && (qsets[s] & bits) == 0) ++gain;
      if (gain > best_gain) best = t, best_gain = gain;
    }
    const unsigned bits = triple_mask(all[best]);
    for (std::size_t s = 0; s < qsets.size(); ++s) {
      if (!covered[s] && (qsets[s] & bits) == 0) covered[s] = 1, --left;
    }
    out.push_back(all[best]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Scene triple_scene(const Scene& scene, int stop, const std::array<int, 3>& k,
                   const std::array<int, 3>& t) {
  Scene s;
  s.beacons = {scene.beacons[k[0]], scene.beacons[k[1]], scene.beacons[k[2]]};
  if (!scene.beacon_error.empty()) {
    s.beacon_error = {scene.beacon_error_at(k[0]), scene.beacon_error_at(k[1]),
                      scene.beacon_error_at(k[2])};
  }
  s.range_min = scene.range_min;
  s.range_max = scene.range_max;
  s.azimuth_error_arcsec = scene.azimuth_error_arcsec;
  s.elevation_error_arcsec = scene.elevation_error_arcsec;
  s.angle_sigma = scene.angle_sigma;
  s.bound_sigmas = scene.bound_sigmas;
  s.angles = scene.angles;
  s.target_error = scene.target_error;
  s.odometry_error = scene.odometry_error;
  s.model_noise = scene.model_noise;
  s.sensor_in_vehicle = scene.sensor_in_vehicle;
  s.tracked = scene.tracked;
  Stop st;
  const Stop& from = scene.stops[stop];
  st.measurements = {from.measurements[t[0]], from.measurements[t[1]], from.measurements[t[2]]};
  s.stops.push_back(std::move(st));
  return s;
}

bool pair_reachable(const Interval& a, const Interval& d2, double range_min, double range_max) {
  // g(r, s, a) = r^2 + s^2 - a r s over [lo, hi]^2 decreases in a; for a in [-2, 2] it is convex
  // in (r, s), least at (lo, lo) (its gradient there points into the box) and greatest at a
  // vertex. Reachable iff min g(a_hi) <= d2_hi and max g(a_lo) >= d2_lo (g is continuous).
  const Interval lo = decimal(range_min), hi = decimal(range_max);
  const Interval ah(std::min(a.hi(), 2.0)), al(std::max(a.lo(), -2.0));
  const Interval least = (Interval(2.0) - ah) * sqr(lo);
  const Interval most = max(max((Interval(2.0) - al) * sqr(lo), (Interval(2.0) - al) * sqr(hi)),
                            sqr(lo) + sqr(hi) - al * lo * hi);
  return least.lo() <= d2.hi() && most.hi() >= d2.lo();
}

void decide_status(LocateResult* result, bool incomplete, const std::string& why,
                   const std::string& contradicted) {
  const int last_stop = static_cast<int>(result->stops.size()) - 1;
  if (incomplete) {
    result->status = LocateStatus::kIncomplete;
    result->message = last_stop < 0 ? why + "; no stop is listed, so nothing may be concluded"
                                    : why + "; the candidates of the stops listed (0 to " +
                                          std::to_string(last_stop) + ") are guaranteed supersets";
    return;
  }
  const StopResult& last = result->stops.back();
  if (last.candidates.empty()) {
    result->status = LocateStatus::kEmpty;
    result->message = "no pose is consistent with the data at stop " + std::to_string(last_stop) +
                      ": the measurements" + (last_stop > 0 ? " or the odometry" : "") +
                      " contradict " + contradicted;
  } else if (last.candidates.size() == 1) {
    result->status = LocateStatus::kUnique;
    result->world_T_vehicle = last.candidates[0].world_T_vehicle;
    result->pose_stop = last_stop;
    result->pose_candidate = 0;
    if (!last.candidates[0].newton_converged) {
      result->message =
          "Newton-Raphson did not converge inside the candidate; the pose is that of its centre";
    }
  } else {
    result->status = LocateStatus::kAmbiguous;
  }
}

LocateResult locate_many(const Scene& scene, const LocateOptions& options,
                         Clock::time_point start) {
  LocateResult result;
  Budget budget(options, start, /*adaptive=*/false);
  // The pavings stop at a share of the deadline; what is built from them at the deadline itself.
  const Clock::time_point call_deadline = Budget::deadline_after(start, options.deadline_seconds);
  LocateStats& stats = result.stats;
  bool incomplete = false;
  std::string why;
  std::size_t reported = 0;  // candidates in the stops kept so far
  std::vector<Prediction> predictions;
  const BeaconLines lines(scene.beacons);
  for (int stop = 0; stop < static_cast<int>(scene.stops.size()); ++stop) {
    if (stop > 0) {
      const StopResult& prev = result.stops.back();
      if (prev.candidates.empty()) break;
      if (prev.candidates.size() == 1 && !options.all_stops) break;
      const Interval delta = odometry_interval(*scene.stops[stop].odometry, scene.odometry_error);
      const Interval alpha = decimal_bound(scene.model_noise);
      predictions.clear();
      for (const Candidate& c : prev.candidates)
        predictions.push_back(predict_sensor(scene, c, delta, alpha));
    }
    std::vector<std::vector<Interval>> predicted;
    for (const Prediction& p : predictions) predicted.push_back(p.reach);
    const StopData d = stop_data(scene, lines, stop, stop > 0 ? &predicted : nullptr);
    const auto t0 = Clock::now();
    // The stop's parts, each box kept only where some prediction of the previous stop reaches
    // its sensor position.
    auto link = [&](StopParts* parts, std::vector<std::vector<int>>* parents) {
      parents->clear();
      for (auto it = parts->by_matching.begin(); it != parts->by_matching.end();) {
        std::vector<int> from;
        if (stop > 0) {
          // By position only: a candidate's matching may hold a measurement the data cannot
          // tell from a beacon's direction (docs/locate.md), so matchings are not compared.
          for (std::size_t p = 0; p < predictions.size(); ++p) from.push_back(static_cast<int>(p));
          for (Part& part : it->second) {
            std::vector<DistanceBox> boxes;
            std::vector<PoseEnclosure> encl;
            for (std::size_t b = 0; b < part.boxes.size(); ++b) {
              bool reached = false;
              for (const int p : from) {
                if (meets(predictions[p].sensor, part.enclosures[b].sensor_position)) {
                  reached = true;
                  break;
                }
              }
              if (reached) {
                boxes.push_back(part.boxes[b]);
                encl.push_back(part.enclosures[b]);
              }
            }
            part.boxes = std::move(boxes);
            part.enclosures = std::move(encl);
          }
          auto& v = it->second;
          v.erase(std::remove_if(v.begin(), v.end(), [](const Part& p) { return p.boxes.empty(); }),
                  v.end());
        }
        if (it->second.empty()) {
          it = parts->by_matching.erase(it);
        } else {
          parents->push_back(from);
          ++it;
        }
      }
    };
    // Memory that runs out is a limit like the others: the stop it cut short is not reported.
    // Caught here as well as around build() so that a recheck with bisect that runs out says so.
    const auto search = [&](PavingMethod method) {
      try {
        return search_stop(scene, d, options, method, &budget, &stats);
      } catch (const std::bad_alloc&) {
        StopParts cut;
        cut.incomplete = true;
        cut.why = kOutOfMemory;
        return cut;
      }
    };
    // The stop after its search: the link to the predictions, then one candidate per region.
    // Empty when it is kept; else why it is cut short (memory, the deadline, the candidates).
    StopResult sr;
    const auto build = [&]() -> std::string {
      StopParts parts = search(options.method);
      std::vector<std::vector<int>> parents;
      link(&parts, &parents);
      if (!parts.incomplete && parts.by_matching.empty() &&
          options.method != PavingMethod::kBisect) {
        // "No candidate" must be a proof: pave again with the natural inclusion function.
        ++stats.empty_rechecked;
        parts = search(PavingMethod::kBisect);
        link(&parts, &parents);
        if (!parts.by_matching.empty()) ++stats.empty_overturned;
        if (parts.incomplete)
          parts.why += " while checking with bisect that the stop has no solution";
      }
      stats.paving_ms += ms_since(t0);
      // A search cut short has not paved every base triple, and those left may hold the pose:
      // its candidates are no superset, so the stop is not reported, stop 0 included.
      if (parts.incomplete) return parts.why;
      std::size_t pi = 0;
      for (auto& [matching, ps] : parts.by_matching) {
        // One candidate per connected region: parts of a matching from different bases whose
        // sensor boxes meet are one pose hypothesis (the same poses found from several bases);
        // the components of one base's paving stay distinct, as in the three-beacon engine.
        std::vector<IVector3> hulls;
        for (const Part& p : ps) {
          IVector3 h = p.enclosures.front().sensor_position;
          for (const PoseEnclosure& e : p.enclosures)
            for (int i = 0; i < 3; ++i) h[i] = hull(h[i], e.sensor_position[i]);
          hulls.push_back(h);
        }
        std::vector<int> group(ps.size());
        for (std::size_t i = 0; i < ps.size(); ++i) group[i] = static_cast<int>(i);
        const auto root = [&group](int i) {
          while (group[i] != i) i = group[i] = group[group[i]];
          return i;
        };
        for (std::size_t i = 0; i < ps.size(); ++i)
          for (std::size_t j = i + 1; j < ps.size(); ++j)
            if ((ps[i].base.k != ps[j].base.k || ps[i].base.t != ps[j].base.t) &&
                meets(hulls[i], hulls[j]))
              group[root(static_cast<int>(j))] = root(static_cast<int>(i));
        std::map<int, std::vector<Part>> regions;
        for (std::size_t i = 0; i < ps.size(); ++i)
          regions[root(static_cast<int>(i))].push_back(std::move(ps[i]));
        for (const auto& [g, region] : regions) {
          if (Clock::now() >= call_deadline) return "the deadline was reached";
          if (std::string limit = candidate_limit(sr.candidates.size() + 1, reported);
              !limit.empty())
            return limit;
          Candidate c = make_candidate(scene, d, matching, region, options);
          // The parent: the first prediction whose sensor box meets the candidate's.
          for (const int p : parents[pi]) {
            if (meets(predictions[p].sensor, c.enclosure.sensor_position)) {
              c.parent = p;
              break;
            }
          }
          sr.boxes += c.boxes;
          sr.candidates.push_back(std::move(c));
        }
        ++pi;
      }
      return {};
    };
    std::string cut;
    try {
      cut = build();
    } catch (const std::bad_alloc&) {
      cut = kOutOfMemory;
    }
    if (!cut.empty()) {
      incomplete = true;
      why = cut + " during stop " + std::to_string(stop) + " (not reported)";
      break;
    }
    reported += sr.candidates.size();
    result.stops.push_back(std::move(sr));
  }
  decide_status(&result, incomplete, why, "the stated error bounds or the number of outliers");
  return result;
}

}  // namespace setloc::locate_detail
