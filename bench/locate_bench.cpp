// One-stop and multi-stop localization over seeded random scenes: the time of
// each scene (median, p95, max), boxes evaluated by contract against bisect on
// the same scenes, and the rate at which the truth was covered (always 1).
//
//   build/bench/bench_locate [--scenes N] [--stops S] [--threads T] [--epsilon E] [--bisect]
//   [--hull]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"

namespace {

using namespace setloc;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * (v.size() - 1) + 0.5)];
}

bool covered(const LocateResult& r, const SimulatedScene& sim) {
  const int s = static_cast<int>(r.stops.size()) - 1;
  for (const auto& c : r.stops[s].candidates) {
    if (c.association != sim.association[s]) continue;
    for (const auto& b : c.box_list)
      if (b[0].contains(sim.r[s][0]) && b[1].contains(sim.r[s][1]) && b[2].contains(sim.r[s][2]))
        return true;
  }
  return false;
}

struct Row {
  std::vector<double> ms, paving_ms;
  double evaluations = 0;
  int covered = 0, unique = 0, n = 0;
  std::vector<double> candidates;
  std::vector<double> stops_used;
  double candidates_stop1 = 0;  // summed over scenes that reached stop 1
  int reached_stop1 = 0;
};

Row run(const std::vector<SimulatedScene>& scenes, const LocateOptions& lo) {
  Row row;
  for (const auto& sim : scenes) {
    const auto t0 = std::chrono::steady_clock::now();
    const LocateResult r = locate(sim.scene, lo);
    row.ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    row.evaluations += static_cast<double>(r.stats.boxes_evaluated);
    row.paving_ms.push_back(r.stats.paving_ms);
    row.covered += covered(r, sim) ? 1 : 0;
    row.unique += r.status == LocateStatus::kUnique ? 1 : 0;
    row.candidates.push_back(static_cast<double>(r.stops[0].candidates.size()));
    row.stops_used.push_back(static_cast<double>(r.stops.size()));
    if (r.stops.size() > 1) {
      row.candidates_stop1 += static_cast<double>(r.stops[1].candidates.size());
      ++row.reached_stop1;
    }
    ++row.n;
  }
  return row;
}

void print(const char* name, const Row& r) {
  double mean_stops = 0;
  for (double v : r.stops_used) mean_stops += v;
  mean_stops /= static_cast<double>(r.stops_used.size());
  std::printf(
      "%-8s scenes %4d | total median %7.3f ms p95 %7.3f max %8.3f | paving median %7.3f ms "
      "p95 %7.3f max %8.3f | mean evals %8.0f | truth covered %d/%d | unique %d | median "
      "candidates(stop 0) %.0f | median stops %.0f | mean stops %.3f | mean candidates(stop 1) "
      "%.3f\n",
      name, r.n, percentile(r.ms, 0.5), percentile(r.ms, 0.95),
      *std::max_element(r.ms.begin(), r.ms.end()), percentile(r.paving_ms, 0.5),
      percentile(r.paving_ms, 0.95), *std::max_element(r.paving_ms.begin(), r.paving_ms.end()),
      r.evaluations / r.n, r.covered, r.n, r.unique, percentile(r.candidates, 0.5),
      percentile(r.stops_used, 0.5), mean_stops,
      r.reached_stop1 ? r.candidates_stop1 / r.reached_stop1 : 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 200, stops = 1, threads = 1;
  double epsilon = 0.1;
  bool bisect = false, hull = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc)
      scenes = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--stops") && i + 1 < argc)
      stops = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--threads") && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--epsilon") && i + 1 < argc)
      epsilon = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--bisect"))
      bisect = true;
    else if (!std::strcmp(argv[i], "--hull"))
      hull = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_locate [--scenes N] [--stops S] [--threads T] [--epsilon E] "
                   "[--bisect] [--hull]\n");
      return 2;
    }
  }
  std::mt19937_64 rng(20261213);
  SimulationOptions o;
  o.stops = stops;
  o.max_turn_deg = 0.0;
  std::vector<SimulatedScene> sims;
  for (int i = 0; i < scenes; ++i) sims.push_back(simulate_scene(o, &rng));
  LocateOptions lo;
  lo.threads = threads;
  lo.keep_boxes = true;
  lo.epsilon = epsilon;
  std::printf(
      "bench_locate: %d seeded scenes, %d stop(s), errors +-100 arcsec, eps %g m, %d thread(s)\n",
      scenes, stops, epsilon, threads);
  const Row contract = run(sims, lo);
  print("contract", contract);
  if (hull) {
    // Paper 001's prediction (one hull per candidate) against the default
    // (every predicted box kept), on the same scenes.
    LocateOptions h = lo;
    h.prediction = Prediction::kHull;
    const Row b = run(sims, h);
    print("hull", b);
  }
  if (bisect) {
    lo.method = PavingMethod::kBisect;
    const Row b = run(sims, lo);
    print("bisect", b);
    std::printf("evaluations bisect / contract: %.1fx\n", b.evaluations / contract.evaluations);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak memory (max RSS): %.1f MB\n", ru.ru_maxrss / 1024.0);
  return 0;
}
