// Many-beacon sites (docs/locate.md, "Many beacons"): the first stop's time and box evaluations
// over seeded sites, 200 m x 200 m, beacons at heights 0-10 m, +-20", epsilon 0.1 m, the sensor
// seeing the beacons within 120 m, on one core:
//   N 8, M 5 of which 1 spurious, q 1;  N 20, M 8 of which 2 spurious, q 2;
//   N 3, M 3, q 0 through locate() (the three-beacon engine) beside the many-beacon path;
//   and, for N 8, the box evaluations of enumerating every assignment of three measurements to
//   three beacons with the three-beacon engine, on the same sites;
//   N 8 of which 4 on a line (prisms along a road), M 5, q 0, and M 6 of which 1 spurious, q 1;
//   N 10 of which 4 + 4 on two parallel lines (both sides of a road), the same M and q;
//   N 9 of which 4 + 4 on two lines that cross at a beacon both hold (roads crossing at a prism),
//   the same M and q.
//
//   build/bench/bench_sites [--sites N] [--seed S] [--only 8|20|3|line]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "setloc/locate/distance_set.hpp"
#include "setloc/locate/locate.hpp"
#include "setloc/simulation.hpp"
#include "sivia/paver.hpp"

namespace {

using namespace setloc;
using Clock = std::chrono::steady_clock;

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

bool covers(const LocateResult& r, const SimulatedSite& sim) {
  const Eigen::Vector3d p = sim.world_T_sensor[0].translation();
  for (const Candidate& c : r.stops[0].candidates) {
    bool in = contains(c.enclosure.sensor_position, p);
    for (std::size_t k = 0; k < c.matching.size() && in; ++k)
      in = c.matching[k] < 0 || c.matching[k] == sim.matching[0][k];
    if (in) return true;
  }
  return false;
}

// line: the first `line` beacons on one line (SiteOptions::line_beacons), 0 for none; second: the
// next `second` on a line beside it (SiteOptions::second_line_beacons), or across it through one
// of its beacons when `crossing` (SiteOptions::crossing_lines); target_error: the scene's (each
// direction of a point that far from its beacon, SiteOptions::target_error).
std::vector<SimulatedSite> sites(int n_beacons, int measured, int spurious, int count,
                                 std::uint64_t seed, int line = 0, int second = 0,
                                 bool crossing = false, double target_error = 0.0) {
  std::mt19937_64 rng(seed);
  SiteOptions o;
  o.beacons = n_beacons;
  o.line_beacons = line;
  o.second_line_beacons = second;
  o.crossing_lines = crossing;
  o.measured = measured;
  o.spurious = spurious;
  o.outliers = spurious;
  o.bound_arcsec = 20.0;
  o.visibility = 120.0;
  o.stops = 1;
  o.target_error = target_error;
  std::vector<SimulatedSite> out;
  for (int i = 0; i < count; ++i) out.push_back(simulate_site(o, &rng));
  return out;
}

struct Row {
  std::vector<double> ms, evaluations, candidates;
  int covered = 0, unique = 0, incomplete = 0;
};

Row run(const std::vector<SimulatedSite>& v, const LocateOptions& lo) {
  Row row;
  for (const auto& sim : v) {
    const auto t0 = Clock::now();
    const LocateResult r = locate(sim.scene, lo);
    row.ms.push_back(ms_since(t0));
    row.evaluations.push_back(static_cast<double>(r.stats.boxes_evaluated));
    row.candidates.push_back(static_cast<double>(r.stops[0].candidates.size()));
    row.covered += covers(r, sim) ? 1 : 0;
    row.unique += r.status == LocateStatus::kUnique ? 1 : 0;
    row.incomplete += r.status == LocateStatus::kIncomplete ? 1 : 0;
  }
  return row;
}

void print(const char* name, const Row& r) {
  double sum = 0;
  for (double e : r.evaluations) sum += e;
  std::printf(
      "%-34s sites %3zu | first stop median %8.2f ms p95 %8.2f max %8.2f | evals median %8.0f "
      "mean %8.0f | candidates median %.0f max %.0f | truth covered %d | unique %d | "
      "incomplete %d\n",
      name, r.ms.size(), percentile(r.ms, 0.5), percentile(r.ms, 0.95),
      *std::max_element(r.ms.begin(), r.ms.end()), percentile(r.evaluations, 0.5),
      sum / static_cast<double>(r.evaluations.size()), percentile(r.candidates, 0.5),
      *std::max_element(r.candidates.begin(), r.candidates.end()), r.covered, r.unique,
      r.incomplete);
}

// Every assignment of three measurements to three beacons paved as the three-beacon engine paves
// an association at stop 0 (its DistanceSet separator over the range box, contract mode): the
// evaluations summed. locate() itself would add its bisect recheck of every empty stop, which
// dominates on wrong triples, so the engine's paving alone is the fair comparison.
double enumerate_triples(const SimulatedSite& sim, const LocateOptions& lo, double* ms) {
  const Scene& s = sim.scene;
  const int n = static_cast<int>(s.beacons.size());
  const int m = static_cast<int>(s.stops[0].measurements.size());
  double evaluations = 0;
  const auto t0 = Clock::now();
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b)
      for (int c = b + 1; c < n; ++c)
        for (int i = 0; i < m; ++i)
          for (int j = i + 1; j < m; ++j)
            for (int k = j + 1; k < m; ++k) {
              Scene t = s;
              t.outliers = 0;
              t.beacons = {s.beacons[a], s.beacons[b], s.beacons[c]};
              t.stops[0].measurements = {s.stops[0].measurements[i], s.stops[0].measurements[j],
                                         s.stops[0].measurements[k]};
              const StopIntervals si = stop_intervals(t.stops[0], t);
              const IVector3 d2 = squared_beacon_distances(t);
              for (const Association& assoc : kAssociations) {
                const DistanceSet set(si.for_association(assoc), d2);
                sivia::PaverOptions po;
                po.epsilon = lo.epsilon;
                po.threads = 1;
                const auto paving = sivia::pave_separated(
                    set, DistanceBox::filled(Interval(t.range_min, t.range_max)), po);
                evaluations += static_cast<double>(paving.stats.boxes_evaluated);
              }
            }
  *ms = ms_since(t0);
  return evaluations;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 200;
  std::uint64_t seed = 1;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--sites") && i + 1 < argc) {
      count = std::atoi(argv[++i]);
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (!std::strcmp(argv[i], "--only") && i + 1 < argc) {
      only = argv[++i];
    } else {
      std::fprintf(stderr, "usage: bench_sites [--sites N] [--seed S] [--only 8|20|3|line]\n");
      return 2;
    }
  }
  LocateOptions lo;
  lo.threads = 1;
  lo.epsilon = 0.1;
  if (only.empty() || only == "8") {
    const auto v = sites(8, 4, 1, count, seed);
    const Row many = run(v, lo);
    print("N 8, M 5 (1 spurious), q 1", many);
    // The enumeration, on the same sites.
    const int k = count;
    double many_evals = 0, enum_evals = 0, enum_ms = 0, many_ms = 0;
    for (int i = 0; i < k; ++i) {
      many_evals += many.evaluations[i];
      many_ms += many.ms[i];
      double ms = 0;
      enum_evals += enumerate_triples(v[i], lo, &ms);
      enum_ms += ms;
    }
    std::printf(
        "N 8 on the same %d sites: many-beacon engine %.0f evals (%.1f ms) | every assignment "
        "of 3 measurements to 3 beacons paved as the three-beacon engine does %.0f evals (%.1f ms) "
        "| "
        "ratio %.1fx fewer\n",
        k, many_evals, many_ms, enum_evals, enum_ms, enum_evals / many_evals);
  }
  if (only.empty() || only == "20") {
    print("N 20, M 8 (2 spurious), q 2", run(sites(20, 6, 2, count, seed + 1), lo));
  }
  if (only.empty() || only == "line") {
    // A line of beacons is no base: bases are triples of the first q + 4 + 1 measurements.
    print("N 8 (4 on a line), M 5, q 0", run(sites(8, 5, 0, count, seed + 3, 4), lo));
    print("N 8 (4 on a line), M 6 (1 spurious), q 1", run(sites(8, 5, 1, count, seed + 4, 4), lo));
    print("N 10 (4 + 4 on two lines), M 5, q 0", run(sites(10, 5, 0, count, seed + 5, 4, 4), lo));
    print("N 10 (4 + 4 on two lines), M 6 (1 spurious), q 1",
          run(sites(10, 5, 1, count, seed + 6, 4, 4), lo));
    print("N 9 (4 + 4 on crossing lines), M 5, q 0",
          run(sites(9, 5, 0, count, seed + 7, 4, 4, true), lo));
    print("N 9 (4 + 4 on crossing lines), M 6 (1 spurious), q 1",
          run(sites(9, 5, 1, count, seed + 8, 4, 4, true), lo));
    // Prisms sighted off their centres: every pair of the witness test widened by target angles.
    print("N 10 (4 + 4 on two lines), M 6 (1 spurious), q 1, target_error 5 mm",
          run(sites(10, 5, 1, count, seed + 9, 4, 4, /*crossing=*/false, /*target_error=*/0.005),
              lo));
  }
  if (only.empty() || only == "3") {
    // The same three-beacon sites through locate() and through the many-beacon path, which
    // locate() takes when a scene declares a fourth beacon: the fourth is placed far outside
    // the range (never seen), so both answer the same question, alternately, in one run.
    const auto v = sites(3, 3, 0, count, seed + 2);
    std::vector<SimulatedSite> w = v;
    for (auto& sim : w) {
      sim.scene.beacons.push_back(Eigen::Vector3d(1e5, 1e5, 1e4));
      for (auto& m : sim.matching) m.push_back(-1);
    }
    Row three, many;
    for (int round = 0; round < 2; ++round) {
      const Row a = run(v, lo), b = run(w, lo);
      if (round == 1) three = a, many = b;
    }
    print("N 3, M 3, q 0: three-beacon engine", three);
    print("N 3, M 3, q 0: many-beacon path (+1 far)", many);
  }
  return 0;
}
