// Fixes a robot from three bearings with the installed library and prints it.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "setloc/interval.hpp"
#include "setloc/planar/ggt.hpp"
#include "setloc/version.hpp"

int main() {
  using namespace setloc::planar;
  const Beacons beacons = {{{0.0, 1.0}, {-0.866, -0.5}, {0.866, -0.5}}};
  // Robot at (0.2, -0.1), heading 30 degrees.
  const double x = 0.2, y = -0.1, heading = std::numbers::pi / 6;
  Bearings bearings{};
  for (int k = 0; k < 3; ++k) {
    bearings[k] = std::atan2(beacons[k].y - y, beacons[k].x - x) - heading;
  }
  const Fix fix = ggt(beacons, bearings);
  const setloc::Interval enclosure = setloc::cos(setloc::Interval(0.5, 0.6));
  std::printf("setloc %s: %s x=%.6f y=%.6f theta=%.6f cos[0.5,0.6]=[%.6f,%.6f]\n",
              setloc::version(), to_string(fix.status), fix.x, fix.y, fix.theta, enclosure.lo(),
              enclosure.hi());
  // The library linked is the one whose package config find_package() read.
  if (std::strcmp(setloc::version(), SETLOC_PACKAGE_VERSION) != 0) {
    std::printf("setloc::version() is %s, the package config says %s\n", setloc::version(),
                SETLOC_PACKAGE_VERSION);
    return 1;
  }
  const bool ok = fix.status == FixStatus::kOk && std::fabs(fix.x - x) < 1e-9 &&
                  std::fabs(fix.y - y) < 1e-9 && std::fabs(fix.theta - heading) < 1e-9;
  return ok ? 0 : 1;
}
