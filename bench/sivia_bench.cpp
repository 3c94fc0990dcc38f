// Set inverter benchmarks: box evaluations per second on the 3-D cosine-law system (the
// localisation's workload), bisect against contract, thread scaling, connected components of
// about a million boxes. Correctness is reported beside speed: truth_covered is 1 when the true
// distances lie in the paving. Results and the command: docs/sivia.md.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "../tests/sivia/cosine_law.hpp"
#include "sivia/components.hpp"
#include "sivia/contractor.hpp"
#include "sivia/hc4.hpp"
#include "sivia/inclusion_test.hpp"
#include "sivia/paver.hpp"

namespace setloc::sivia {
namespace {

using testing::CosineLawContractor;
using testing::CosineLawProblem;
using testing::CosineLawTest;

enum Variant { kBisect = 0, kContractProjection = 1, kContractHc4 = 2, kSeparator = 3 };

const CosineLawProblem& problem() {
  static const CosineLawProblem p = testing::make_cosine_law_problem(20240601);
  return p;
}

Paving<3> pave_cosine_law(int variant, double epsilon, int threads) {
  const CosineLawProblem& p = problem();
  static const CosineLawTest test(p);
  static const CosineLawContractor projection(p);
  static const Hc4<3> hc4 = testing::cosine_law_hc4(p);
  PaverOptions o;
  o.epsilon = epsilon;
  o.threads = threads;
  o.mode = variant == kBisect ? Mode::kBisect : Mode::kContract;
  if (variant == kContractHc4) return pave(test, hc4, p.initial, o);
  if (variant == kSeparator) return pave_separated(projection, p.initial, o);
  return pave(test, projection, p.initial, o);
}

void report(benchmark::State& state, const Paving<3>& p, std::uint64_t evaluations) {
  std::vector<Component<3>> comps;
  state.counters["components"] = connected_components(p, &comps);
  state.counters["evals"] = static_cast<double>(p.stats.boxes_evaluated);
  state.counters["inner"] = static_cast<double>(p.inner.size());
  state.counters["boundary"] = static_cast<double>(p.boundary.size());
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
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// All six beacon-measurement associations in one paving (paper 001 eq. 11): the union of the six
// sets, decided by union_test and contracted by union_of. Args: contract, threads.
void BM_SixAssociations(benchmark::State& state) {
  const auto problem_for = [](std::array<int, 3> m) {
    return testing::make_cosine_law_problem(20240601, 100.0, m);
  };
  static const std::array<CosineLawProblem, 6> p = {problem_for({0, 1, 2}), problem_for({0, 2, 1}),
                                                    problem_for({1, 0, 2}), problem_for({1, 2, 0}),
                                                    problem_for({2, 0, 1}), problem_for({2, 1, 0})};
  const auto test = union_test<3>(CosineLawTest(p[0]), CosineLawTest(p[1]), CosineLawTest(p[2]),
                                  CosineLawTest(p[3]), CosineLawTest(p[4]), CosineLawTest(p[5]));
  const auto ctc =
      union_of<3>(CosineLawContractor(p[0]), CosineLawContractor(p[1]), CosineLawContractor(p[2]),
                  CosineLawContractor(p[3]), CosineLawContractor(p[4]), CosineLawContractor(p[5]));
  PaverOptions o;
  o.epsilon = 0.1;
  o.mode = state.range(0) == 0 ? Mode::kBisect : Mode::kContract;
  o.threads = static_cast<int>(state.range(1));
  std::uint64_t evaluations = 0;
  Paving<3> last;
  for (auto _ : state) {
    last = pave(test, ctc, p[0].initial, o);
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
    const CosineLawTest* inner;
    std::vector<Box<3>>* boxes;
    Verdict test(const Box<3>& b) const {
      boxes->push_back(b);
      return inner->test(b);
    }
  };
  const CosineLawTest t(problem());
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
