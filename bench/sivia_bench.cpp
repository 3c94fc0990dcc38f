// Set inverter benchmarks: box evaluations per second on the 3-D cosine-law system (the
// localisation's workload), bisect against contract, thread scaling, connected components of
// about a million boxes. Correctness is reported beside speed: truth_covered is 1 when the true
// distances lie in the paving. Results and the command: docs/sivia.md.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "setloc/interval_matrix.hpp"
#include "setloc/locate/distance_set.hpp"
#include "setloc/measurement.hpp"
#include "setloc/simulation.hpp"
#include "sivia/components.hpp"
#include "sivia/contractor.hpp"
#include "sivia/hc4.hpp"
#include "sivia/inclusion_test.hpp"
#include "sivia/paver.hpp"

namespace setloc::sivia {
namespace {

// The engine's variants: kBisect is `--method bisect` (the natural inclusion function),
// kSeparator `--method contract` (DistanceSet::separate as locate() builds it: the ring, then
// the exact projection on what it leaves undecided), kContractHc4 `--method hc4`;
// kContractProjection runs the ring's contract() and test() as two calls, kRingOnly the ring
// separator alone.
enum Variant {
  kBisect = 0,
  kContractProjection = 1,
  kContractHc4 = 2,
  kSeparator = 3,
  kRingOnly = 4
};

// One stop of three beacons about 30 m apart seen from about 50 m, ±100" (simulation.hpp).
struct Problem {
  Scene scene;
  std::array<double, 3> truth{};
  Box<3> initial = Box<3>::filled(Interval(1.0, 200.0));
};

std::array<Eigen::Vector3d, 3> problem_beacons() {
  return {Eigen::Vector3d(48.0, 3.0, 16.0), Eigen::Vector3d(52.0, 17.0, -7.0),
          Eigen::Vector3d(46.0, -14.0, -9.0)};
}

const Problem& problem() {
  static const Problem p = [] {
    const std::array<Eigen::Vector3d, 3> beacons = problem_beacons();
    std::mt19937_64 rng(20240601);
    Problem q;
    q.scene = simulate_stop(beacons, Pose(), 100.0, ErrorDraw::kUniform, &rng);
    for (int k = 0; k < 3; ++k) q.truth[k] = beacons[k].norm();
    return q;
  }();
  return p;
}

// The association as issue 14 measured Codac 2's SepInverse on it (outer volume 0.386 at
// epsilon 0.1): the same three beacons, the errors of seed 20240601 drawn within 99.9 % of
// +-100" on each azimuth and elevation, and [a] as the natural form of eq. 5 over the direction
// intervals (looser than measurement.cpp's, so its set is larger than problem()'s).
DistanceSet issue_set() {
  const std::array<Eigen::Vector3d, 3> beacons = problem_beacons();
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Interval error = arcsec_to_rad(Interval(-100.0, 100.0));
  const double arcsec = 0.999 * pi().mid() / 648000.0;
  std::array<Interval, 3> cl, sl, cs, ss;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& b = beacons[k];
    const double lambda = std::atan2(b.y(), b.x()) + 100.0 * arcsec * unit(rng);
    const double sigma = std::atan(b.z() / b.head<2>().norm()) + 100.0 * arcsec * unit(rng);
    const Interval l = Interval(lambda) + error, e = Interval(sigma) + error;
    cl[k] = cos(l);
    sl[k] = sin(l);
    cs[k] = cos(e);
    ss[k] = sin(e);
  }
  IVector3 a, d2;
  for (int n = 0; n < 3; ++n) {
    const int i = kBeaconPairs[n][0], j = kBeaconPairs[n][1];
    a[n] = Interval(2.0) *
           (cs[i] * cl[i] * cs[j] * cl[j] + cs[i] * sl[i] * cs[j] * sl[j] + ss[i] * ss[j]);
    d2[n] = Interval(0.0);
    for (int c = 0; c < 3; ++c) d2[n] += sqr(Interval(beacons[i][c]) - Interval(beacons[j][c]));
  }
  return DistanceSet(a, d2);
}

Paving<3> pave_cosine_law(int variant, double epsilon, int threads) {
  const Problem& p = problem();
  static const DistanceSet set = distance_set(p.scene, 0, {0, 1, 2});
  static const DistanceSet ring =
      distance_set(p.scene, 0, {0, 1, 2}, DistanceSet::Projection::kRing);
  static const Hc4<3> hc4 = distance_hc4(set);
  PaverOptions o;
  o.epsilon = epsilon;
  o.threads = threads;
  o.mode = variant == kBisect ? Mode::kBisect : Mode::kContract;
  if (variant == kBisect) return pave(NaturalDistanceTest(set), p.initial, o);
  if (variant == kContractHc4) return pave(hc4, hc4, p.initial, o);
  if (variant == kSeparator) return pave_separated(set, p.initial, o);
  if (variant == kRingOnly) return pave_separated(ring, p.initial, o);
  return pave(ring, ring, p.initial, o);
}

void report(benchmark::State& state, const Paving<3>& p, std::uint64_t evaluations) {
  std::vector<Component<3>> comps;
  state.counters["components"] = connected_components(p, &comps);
  state.counters["evals"] = static_cast<double>(p.stats.boxes_evaluated);
  state.counters["inner"] = static_cast<double>(p.inner.size());
  state.counters["boundary"] = static_cast<double>(p.boundary.size());
  state.counters["inner_volume"] = volume(p.inner);
  state.counters["outer_volume"] = volume(p.inner) + volume(p.boundary);
  state.counters["truth_covered"] =
      contains(p.inner, problem().truth) || contains(p.boundary, problem().truth) ? 1 : 0;
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
}

// Args: variant, epsilon in mm, threads.
void BM_CosineLaw(benchmark::State& state) {
  const int variant = static_cast<int>(state.range(0));
  const double epsilon = static_cast<double>(state.range(1)) * 1e-3;
  const int threads = static_cast<int>(state.range(2));
  std::uint64_t evaluations = 0;
  Paving<3> last;
  for (auto _ : state) {
    Paving<3> p = pave_cosine_law(variant, epsilon, threads);
    evaluations += p.stats.boxes_evaluated;
    benchmark::DoNotOptimize(p.boundary.data());
    last = std::move(p);
  }
  report(state, last, evaluations);
}
BENCHMARK(BM_CosineLaw)
    ->ArgNames({"variant", "eps_mm", "threads"})
    ->Args({kBisect, 100, 1})
    ->Args({kContractProjection, 100, 1})
    ->Args({kContractHc4, 100, 1})
    ->Args({kBisect, 100, 2})
    ->Args({kContractProjection, 100, 2})
    ->Args({kBisect, 10, 1})
    ->Args({kBisect, 10, 2})
    ->Args({kContractProjection, 10, 1})
    ->Args({kContractProjection, 10, 2})
    ->Args({kContractHc4, 10, 1})
    ->Args({kContractHc4, 10, 2})
    ->Args({kBisect, 5, 1})
    ->Args({kBisect, 5, 2})
    ->Args({kSeparator, 100, 1})
    ->Args({kSeparator, 100, 2})
    ->Args({kSeparator, 10, 1})
    ->Args({kSeparator, 10, 2})
    ->Args({kContractProjection, 5, 1})
    ->Args({kSeparator, 5, 1})
    ->Args({kSeparator, 5, 2})
    ->Args({kRingOnly, 100, 1})
    ->Args({kRingOnly, 10, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Tightness at epsilon 0.1 on the association issue 14 measured Codac on (issue_set), the
// engine's separator (arg 1) against the ring alone (arg 0): outer_volume beside the evaluations.
void BM_IssueTightness(benchmark::State& state) {
  static const DistanceSet engine = issue_set();
  static const DistanceSet ring = [] {
    const DistanceSet s = issue_set();
    IVector3 a, d2;
    for (int n = 0; n < 3; ++n) {
      a[n] = s.constraints()[n].a;
      d2[n] = s.constraints()[n].d2;
    }
    return DistanceSet(a, d2, DistanceSet::Projection::kRing);
  }();
  PaverOptions o;
  o.epsilon = 0.1;
  o.threads = 1;
  std::uint64_t evaluations = 0;
  Paving<3> last;
  for (auto _ : state) {
    last = pave_separated(state.range(0) ? engine : ring, problem().initial, o);
    evaluations += last.stats.boxes_evaluated;
  }
  report(state, last, evaluations);
}
BENCHMARK(BM_IssueTightness)
    ->ArgNames({"engine"})
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// All six beacon-measurement associations in one paving (paper 001 eq. 11): the union of the six
// sets, decided by union_test and contracted by union_of. Args: contract, threads.
void BM_SixAssociations(benchmark::State& state) {
  const auto set = [](int a) { return distance_set(problem().scene, 0, kAssociations[a]); };
  const auto test = union_test<3>(set(0), set(1), set(2), set(3), set(4), set(5));
  const auto ctc = union_of<3>(set(0), set(1), set(2), set(3), set(4), set(5));
  PaverOptions o;
  o.epsilon = 0.1;
  o.mode = state.range(0) == 0 ? Mode::kBisect : Mode::kContract;
  o.threads = static_cast<int>(state.range(1));
  std::uint64_t evaluations = 0;
  Paving<3> last;
  for (auto _ : state) {
    last = pave(test, ctc, problem().initial, o);
    evaluations += last.stats.boxes_evaluated;
  }
  report(state, last, evaluations);
}
BENCHMARK(BM_SixAssociations)
    ->ArgNames({"contract", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The inclusion test alone on the boxes a bisect paving evaluates: the cost of one evaluation.
void BM_CosineLawTestOnly(benchmark::State& state) {
  struct Recorder {
    const DistanceSet* inner;
    std::vector<Box<3>>* boxes;
    Verdict test(const Box<3>& b) const {
      boxes->push_back(b);
      return inner->test(b);
    }
  };
  const DistanceSet t = distance_set(problem().scene, 0, {0, 1, 2});
  std::vector<Box<3>> boxes;
  PaverOptions o;
  o.epsilon = 0.1;
  pave(Recorder{&t, &boxes}, problem().initial, o);
  std::int64_t n = 0;
  for (auto _ : state) {
    int acc = 0;
    for (const Box<3>& b : boxes) acc += static_cast<int>(t.test(b));
    benchmark::DoNotOptimize(acc);
    n += static_cast<std::int64_t>(boxes.size());
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CosineLawTestOnly);

// A spherical shell 1 <= |x| <= 2 in [-3, 3]³ with HC4: bisect against contract. Args: mode,
// epsilon in mm.
void BM_Shell(benchmark::State& state) {
  Tape t(3);
  const Term f = sqr(t.var(0)) + sqr(t.var(1)) + sqr(t.var(2));
  const Hc4<3> shell(t, {{f, Interval(1.0, 4.0)}});
  PaverOptions o;
  o.mode = state.range(0) == 0 ? Mode::kBisect : Mode::kContract;
  o.epsilon = static_cast<double>(state.range(1)) * 1e-3;
  std::uint64_t evaluations = 0;
  Paving<3> last;
  for (auto _ : state) {
    last = pave(shell, shell, Box<3>::filled(Interval(-3.0, 3.0)), o);
    evaluations += last.stats.boxes_evaluated;
  }
  state.counters["evals"] = static_cast<double>(last.stats.boxes_evaluated);
  state.counters["boxes"] = static_cast<double>(last.size());
  state.counters["inner_volume"] = volume(last.inner);
  state.counters["outer_volume"] = volume(last.inner) + volume(last.boundary);
  state.counters["evals_per_s"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Shell)
    ->ArgNames({"contract", "eps_mm"})
    ->Args({0, 50})
    ->Args({1, 50})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Connected components of about a million boxes. Args: which paving (0: the cosine-law system
// at epsilon 5 mm, 4 blobs; 1: the shell at 15 mm, one shell), whether to list the members.
void BM_Components(benchmark::State& state) {
  static const Paving<3> blobs = pave_cosine_law(kBisect, 0.005, 1);
  static const Paving<3> shell = [] {
    Tape t(3);
    const Term f = sqr(t.var(0)) + sqr(t.var(1)) + sqr(t.var(2));
    const Hc4<3> h(t, {{f, Interval(1.0, 4.0)}});
    PaverOptions o;
    o.epsilon = 0.015;
    o.mode = Mode::kBisect;
    return pave(h, Box<3>::filled(Interval(-3.0, 3.0)), o);
  }();
  const Paving<3>& p = state.range(0) == 0 ? blobs : shell;
  ComponentOptions options;
  options.keep_members = state.range(1) != 0;
  int count = 0;
  for (auto _ : state) {
    std::vector<Component<3>> comps;
    count = connected_components(p, &comps, options);
    benchmark::DoNotOptimize(comps.data());
  }
  state.counters["boxes"] = static_cast<double>(p.size());
  state.counters["components"] = count;
}
BENCHMARK(BM_Components)
    ->ArgNames({"paving", "keep_members"})
    ->Args({0, 1})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace setloc::sivia

BENCHMARK_MAIN();
