#include "setloc/sim/simulate2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "setloc/planar/ggt.hpp"
#include "setloc/planar/total.hpp"
#include "setloc/sim/goniometer.hpp"
#include "setloc/sim/singular_set.hpp"
#include "sivia/parallel.hpp"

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

// Quad precision, 113 significant bits: the line's cross product below exactly. __float128 (a GCC
// extension, in software) where the compiler has it; elsewhere long double, which is quad on
// AArch64 Linux and 64 bits of significand on x86 (ties of coarser grids still exact), and only a
// double where long double is one (there a tie may be left to rounding).
#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 Quad;
#else
typedef long double Quad;
#endif

// The zone of a grid point: within `near` of the singular set, farther than `far`, or between.
// The rounded distance decides, except within 1e-9 (relative) of a threshold. There, for a line,
// the cross product c = u x (p - a) (a, a + u the beacons farthest apart) is formed in quad
// precision, exactly when its bits number at most 113 (with the study's beacons, integers below
// 128: every grid of a side from 2^-27 to 2^15, as its points are 0 or above side / 2000), and
// c^2 is compared with near^2 |u|^2 (far^2 |u|^2), each rounded once at 2^-113: a point exactly
// at the threshold is near (not far), as the documents say, and ties are not left to rounding.
// A circle has no such ties in the study: its radius, sqrt(56610) / 6.6, is irrational, so no
// grid point (rational) is at a rational distance `near` or `far` from it.
class ZoneOf {
 public:
  ZoneOf(const planar::Beacons& b, double near, double far) : singular_(b), near_(near), far_(far) {
    std::size_t i = 0, j = 1;
    double longest = -1.0;
    for (std::size_t p = 0; p < 3; ++p) {
      for (std::size_t q = p + 1; q < 3; ++q) {
        const double l = std::hypot(b[q].x - b[p].x, b[q].y - b[p].y);
        if (l > longest) longest = l, i = p, j = q;
      }
    }
    ax_ = b[i].x;
    ay_ = b[i].y;
    ux_ = b[j].x - b[i].x;
    uy_ = b[j].y - b[i].y;
    const Quad length2 = Quad(ux_) * Quad(ux_) + Quad(uy_) * Quad(uy_);
    near2_ = Quad(near) * Quad(near) * length2;
    far2_ = Quad(far) * Quad(far) * length2;
    for (const planar::Point2& p : b) scale_ = std::max({scale_, std::fabs(p.x), std::fabs(p.y)});
  }

  Zone operator()(double x, double y) const {
    const double d = singular_.distance(x, y);
    const double tolerance = 1e-9 * (std::fabs(x) + std::fabs(y) + scale_ + far_);
    if (singular_.is_line() &&
        (std::fabs(d - near_) <= tolerance || std::fabs(d - far_) <= tolerance)) {
      const Quad c = Quad(ux_) * (Quad(y) - Quad(ay_)) - Quad(uy_) * (Quad(x) - Quad(ax_));
      const Quad c2 = c * c;
      return c2 <= near2_ ? kNear : c2 > far2_ ? kFar : kBetween;
    }
    return d <= near_ ? kNear : d > far_ ? kFar : kBetween;
  }

 private:
  SingularSet singular_;
  double near_, far_;
  double ax_ = 0, ay_ = 0, ux_ = 0, uy_ = 0;
  double scale_ = 0;
  Quad near2_ = 0, far2_ = 0;
};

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
  const double near = kNearFraction * o.side, far = kFarFraction * o.side;
  std::vector<ZoneOf> zone_of;
  for (std::size_t c = 0; c < kConfigs; ++c) {
    ErrorMaps& m = maps[c];
    m.n = n_side;
    m.position.resize(n * n);
    m.orientation_deg.resize(n * n);
    m.zone.resize(n * n);
    zone_of.emplace_back(kStudyConfigurations[c].beacons, near, far);
  }
  const BeaconSites sites = beacon_sites();
  const bool ggt = o.method == planar::Method::kGgt;
  const Goniometer goniometer(o.resolution_deg);
  sivia::for_chunks(n, 2, [&](std::size_t first_row, std::size_t end_row) {
    std::vector<double> measured(sites.sites.size());
    for (std::size_t j = first_row; j != end_row; ++j) {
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
          m.zone[index] = zone_of[c](x, y);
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
