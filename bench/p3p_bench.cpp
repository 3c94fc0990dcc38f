// Lambda Twist P3P: time per call over 10^4 precomputed random scenes, beside the fraction of
// scenes whose true pose (within 1e-6 m and rad) is among the solutions.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "setloc/p3p.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Points = std::array<Vector3d, 3>;

constexpr int kScenes = 10000;
constexpr double kTolerance = 1e-6;

struct Scene {
  Points world;
  Points bearings;
  Matrix3d R_sensor_world;
  Vector3d centre;
};

// The tests' ground-vehicle scenes: beacons >= 10 m apart in a 100 m disc, 0-10 m high; the
// sensor 1-3 m above the ground anywhere in a 120 m square, in a uniformly random attitude.
std::vector<Scene> make_scenes() {
  std::mt19937_64 rng(20240601);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Scene> scenes(kScenes);
  for (Scene& s : scenes) {
    for (;;) {
      for (Vector3d& x : s.world) {
        do {
          x = Vector3d(50.0 * u(rng), 50.0 * u(rng), 5.0 + 5.0 * u(rng));
        } while (x.head<2>().norm() > 50.0);
      }
      const double d01 = (s.world[0] - s.world[1]).norm();
      const double d02 = (s.world[0] - s.world[2]).norm();
      const double d12 = (s.world[1] - s.world[2]).norm();
      const double longest = std::max({d01, d02, d12});
      const double area2 = (s.world[1] - s.world[0]).cross(s.world[2] - s.world[0]).norm();
      if (std::min({d01, d02, d12}) >= 10.0 && area2 >= 0.1 * longest * longest) break;
    }
    do {
      s.centre = Vector3d(60.0 * u(rng), 60.0 * u(rng), 2.0 + u(rng));
    } while (std::any_of(s.world.begin(), s.world.end(),
                         [&](const Vector3d& x) { return (x - s.centre).norm() <= 1.0; }));
    s.R_sensor_world = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().matrix();
    for (int i = 0; i < 3; ++i) {
      s.bearings[i] = (s.R_sensor_world * (s.world[i] - s.centre)).normalized();
    }
  }
  return scenes;
}

const std::vector<Scene>& scenes() {
  static const std::vector<Scene> s = make_scenes();
  return s;
}

bool is_truth(const setloc::P3PPose& p, const Scene& s) {
  const Vector3d centre = -p.sensor_T_world.rotation().transpose() * p.sensor_T_world.translation();
  const double angle =
      Eigen::AngleAxisd(p.sensor_T_world.rotation() * s.R_sensor_world.transpose()).angle();
  return std::abs(angle) <= kTolerance && (centre - s.centre).norm() <= kTolerance;
}

void BM_P3P(benchmark::State& state) {
  const std::vector<Scene>& all = scenes();
  std::vector<setloc::P3PPose> poses;
  poses.reserve(4);
  std::size_t i = 0;
  for (auto _ : state) {
    const Scene& s = all[i];
    benchmark::DoNotOptimize(setloc::p3p(s.bearings, s.world, &poses));
    benchmark::ClobberMemory();
    if (++i == all.size()) i = 0;
  }
  int found = 0;
  for (const Scene& s : all) {
    setloc::p3p(s.bearings, s.world, &poses);
    found += std::any_of(poses.begin(), poses.end(), [&](const auto& p) { return is_truth(p, s); });
  }
  state.counters["found_truth"] = static_cast<double>(found) / static_cast<double>(all.size());
}
BENCHMARK(BM_P3P);

void BM_P3PAllAssociations(benchmark::State& state) {
  const std::vector<Scene>& all = scenes();
  std::vector<setloc::P3PAssociatedPose> poses;
  poses.reserve(24);
  std::size_t i = 0;
  for (auto _ : state) {
    const Scene& s = all[i];
    benchmark::DoNotOptimize(setloc::p3p_all_associations(s.bearings, s.world, &poses));
    benchmark::ClobberMemory();
    if (++i == all.size()) i = 0;
  }
  int found = 0;
  double solutions = 0.0;
  for (const Scene& s : all) {
    setloc::p3p_all_associations(s.bearings, s.world, &poses);
    solutions += static_cast<double>(poses.size());
    found += std::any_of(poses.begin(), poses.end(), [&](const auto& p) {
      return p.association == std::array<int, 3>{0, 1, 2} && is_truth(p.pose, s);
    });
  }
  state.counters["found_truth"] = static_cast<double>(found) / static_cast<double>(all.size());
  state.counters["solutions"] = solutions / static_cast<double>(all.size());
}
BENCHMARK(BM_P3PAllAssociations);

}  // namespace

BENCHMARK_MAIN();
