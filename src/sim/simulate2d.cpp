#include "setloc/sim/simulate2d.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"
#include "setloc/sim/goniometer.hpp"
#include "setloc/sim/singular_set.hpp"

namespace setloc::sim {
namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr std::size_t kConfigs = kStudyConfigurationCount;

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The distinct beacon positions of the study (the configurations relabel two
// sets of three), and for each configuration and label the position's index.
struct BeaconSites {
  std::vector<planar::Point2> sites;
  std::array<std::array<std::size_t, 3>, kConfigs> index{};
};

BeaconSites beacon_sites() {
  BeaconSites s;
  for (std::size_t c = 0; c < kConfigs; ++c) {
    for (std::size_t k = 0; k < 3; ++k) {
      const planar::Point2& b = kStudyConfigurations[c].beacons[k];
      std::size_t i = 0;
      while (i < s.sites.size() && !(s.sites[i].x == b.x && s.sites[i].y == b.y)) ++i;
      if (i == s.sites.size()) s.sites.push_back(b);
      s.index[c][k] = i;
    }
  }
  return s;
}

}  // namespace

int points_per_side(const Simulate2dOptions& o) {
  return static_cast<int>(std::floor(o.side / o.step * (1.0 + 1e-12))) + 1;
}

double heading_of(std::uint64_t seed, std::uint64_t index) {
  const std::uint64_t h = splitmix64(splitmix64(seed) ^ index);
  const double u = static_cast<double>(h >> 11) * 0x1.0p-53;  // [0, 1)
  return std::numbers::pi - 2.0 * std::numbers::pi * u;
}

std::array<ErrorMaps, kStudyConfigurationCount> simulate2d(const Simulate2dOptions& o) {
  std::array<ErrorMaps, kConfigs> maps;
  const int n_side = points_per_side(o);
  const std::size_t n = static_cast<std::size_t>(n_side);
  std::vector<SingularSet> singular;
  for (std::size_t c = 0; c < kConfigs; ++c) {
    ErrorMaps& m = maps[c];
    m.n = n_side;
    m.position.resize(n * n);
    m.orientation_deg.resize(n * n);
    m.zone.resize(n * n);
    singular.emplace_back(kStudyConfigurations[c].beacons);
  }
  const BeaconSites sites = beacon_sites();
  const double near = kNearFraction * o.side, far = kFarFraction * o.side;
  const bool ggt = o.method == planar::Method::kGgt;
  const Goniometer goniometer(o.resolution_deg);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2), [&](const auto& rows) {
    std::vector<double> measured(sites.sites.size());
    for (std::size_t j = rows.begin(); j != rows.end(); ++j) {
      const double y = static_cast<double>(j) * o.step;
      for (std::size_t i = 0; i < n; ++i) {
        const double x = static_cast<double>(i) * o.step;
        const std::size_t index = j * n + i;
        const double theta = heading_of(o.seed, index);
        for (std::size_t s = 0; s < measured.size(); ++s) {
          const planar::Point2& b = sites.sites[s];
          measured[s] = goniometer.measure(std::atan2(b.y - y, b.x - x) - theta);
        }
        for (std::size_t c = 0; c < kConfigs; ++c) {
          ErrorMaps& m = maps[c];
          const double to_singular = singular[c].distance(x, y);
          m.zone[index] = to_singular <= near ? kNear : to_singular > far ? kFar : kBetween;
          const planar::Beacons& b = kStudyConfigurations[c].beacons;
          const planar::Bearings z = {measured[sites.index[c][0]], measured[sites.index[c][1]],
                                      measured[sites.index[c][2]]};
          const planar::Fix f = ggt ? planar::ggt(b, z) : planar::total(b, z);
          if (f.status == planar::FixStatus::kOk) {
            const double ex = f.x - x, ey = f.y - y;
            m.position[index] = static_cast<float>(std::sqrt(ex * ex + ey * ey));
            m.orientation_deg[index] = static_cast<float>(
                std::fabs(planar::rad_to_deg(planar::wrap_angle(f.theta - theta))));
          } else {
            m.position[index] = kNaNf;
            m.orientation_deg[index] = kNaNf;
          }
        }
      }
    }
  });
  return maps;
}

}  // namespace setloc::sim
