// ns per fix of GGT (fast), GGT (reference) and ToTal, one call per fix and
// in batches (ggt_batch, total_batch), over the same 10^6 random poses, with
// the fraction of fixes that match the ground truth beside the speed.
// Beacons (0, 1), (-0.866, -0.5), (0.866, -0.5); robot uniform in [-2, 2]^2,
// heading uniform; bearings precomputed outside the timed loop.
// One benchmark iteration solves all 10^6 bearings, so its time in ms is the
// time per fix in ns; the counter time_per_fix says the same.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"

namespace {

using setloc::planar::Beacons;
using setloc::planar::Bearings;
using setloc::planar::Fix;
using setloc::planar::FixOptions;
using setloc::planar::FixStatus;

constexpr int kPoses = 1000000;
constexpr double kMatch = 1e-6;  // position and heading, against the truth

struct Pose {
  double x, y, theta;
};

struct Dataset {
  Beacons beacons = {{{0.0, 1.0}, {-0.866, -0.5}, {0.866, -0.5}}};
  std::vector<Pose> truth;
  std::vector<Bearings> bearings;
};

const Dataset& dataset() {
  static const Dataset d = [] {
    Dataset s;
    std::mt19937_64 rng(20140601);
    std::uniform_real_distribution<double> coord(-2.0, 2.0);
    std::uniform_real_distribution<double> heading(-std::numbers::pi, std::numbers::pi);
    s.truth.reserve(kPoses);
    s.bearings.reserve(kPoses);
    for (int n = 0; n < kPoses; ++n) {
      const Pose p{coord(rng), coord(rng), heading(rng)};
      Bearings z{};
      for (int i = 0; i < 3; ++i) {
        z[i] = std::atan2(s.beacons[i].y - p.y, s.beacons[i].x - p.x) - p.theta;
      }
      s.truth.push_back(p);
      s.bearings.push_back(z);
    }
    return s;
  }();
  return d;
}

using Solver = Fix (*)(const Beacons&, const Bearings&, const FixOptions&);

using BatchSolver = void (*)(const Beacons&, std::span<const Bearings>, std::span<Fix>,
                             const FixOptions&);

// The fraction of fixes within kMatch of the truth (fixes[n] for pose n).
double match_rate(const std::vector<Fix>& fixes, const Dataset& d) {
  int matched = 0;
  for (int n = 0; n < kPoses; ++n) {
    const Fix& f = fixes[static_cast<std::size_t>(n)];
    const Pose& p = d.truth[static_cast<std::size_t>(n)];
    matched += f.status == FixStatus::kOk && std::hypot(f.x - p.x, f.y - p.y) <= kMatch &&
               std::fabs(setloc::planar::wrap_angle(f.theta - p.theta)) <= kMatch;
  }
  return static_cast<double>(matched) / kPoses;
}

// The counters of both kinds of run; the fixes are computed outside the timed loop.
void report(benchmark::State& state, const std::vector<Fix>& fixes, const Dataset& d) {
  state.counters["time_per_fix"] = benchmark::Counter(
      static_cast<double>(kPoses),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["match_rate"] = match_rate(fixes, d);
}

void solve_all(benchmark::State& state, Solver solve) {
  const Dataset& d = dataset();
  const FixOptions options;
  for (auto _ : state) {
    for (const Bearings& z : d.bearings) {
      Fix f = solve(d.beacons, z, options);
      benchmark::DoNotOptimize(f);
    }
  }
  std::vector<Fix> fixes;
  fixes.reserve(d.bearings.size());
  for (const Bearings& z : d.bearings) fixes.push_back(solve(d.beacons, z, options));
  report(state, fixes, d);
}

// The batch entry points over the same bearings, 1024 at a time into a buffer
// that stays in cache (as the CLI hands them a chunk of rows).
void solve_all_batched(benchmark::State& state, BatchSolver solve) {
  constexpr std::size_t kChunk = 1024;
  const Dataset& d = dataset();
  const FixOptions options;
  std::vector<Fix> fixes(kChunk);
  const std::span<const Bearings> all(d.bearings);
  for (auto _ : state) {
    for (std::size_t n = 0; n < all.size(); n += kChunk) {
      const std::span<const Bearings> chunk = all.subspan(n, std::min(kChunk, all.size() - n));
      solve(d.beacons, chunk, std::span<Fix>(fixes).first(chunk.size()), options);
      benchmark::DoNotOptimize(fixes.data());
      benchmark::ClobberMemory();
    }
  }
  std::vector<Fix> all_fixes(all.size());
  solve(d.beacons, all, all_fixes, options);
  report(state, all_fixes, d);
}

void BM_GgtFast(benchmark::State& state) { solve_all(state, &setloc::planar::ggt); }
void BM_GgtReference(benchmark::State& state) { solve_all(state, &setloc::planar::ggt_reference); }
void BM_Total(benchmark::State& state) { solve_all(state, &setloc::planar::total); }

void BM_GgtBatch(benchmark::State& state) { solve_all_batched(state, &setloc::planar::ggt_batch); }
void BM_TotalBatch(benchmark::State& state) {
  solve_all_batched(state, &setloc::planar::total_batch);
}

BENCHMARK(BM_GgtFast)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GgtReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Total)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GgtBatch)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TotalBatch)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
