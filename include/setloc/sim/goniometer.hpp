// A goniometer of resolution rho (degrees), the measurement model of Esteves,
// Carvalho & Couto 2006, §IV: it reports an angle brought into [0, 360) degrees
// and rounded to the nearest multiple of rho (ties to even, in the current
// rounding mode), so its error is at most rho / 2; rho = 0 reports it exactly.
#pragma once

#include "setloc/planar/fix.hpp"

namespace setloc::sim {

class Goniometer {
 public:
  explicit Goniometer(double rho_deg)
      : rho_(rho_deg),
        per_rho_(rho_deg > 0.0 ? 1.0 / rho_deg : 0.0),
        rounds_(rho_deg > 0.0 && 360.0 * per_rho_ < 0x1.0p51) {}

  // angle_rad: a direction minus a heading, in (-2 pi, 2 pi). Radians in [0, 2 pi].
  double measure(double angle_rad) const {
    double deg = planar::rad_to_deg(angle_rad);
    if (deg < 0.0) deg += 360.0;
    if (deg >= 360.0) deg -= 360.0;
    if (rounds_) {
      // Round to nearest by adding and removing 1.5 * 2^52 (|deg / rho| < 2^51):
      // the current rounding mode, as nearbyint, without the library call.
      constexpr double kShift = 0x1.8p52;
      const double shifted = deg * per_rho_ + kShift;
      deg = (shifted - kShift) * rho_;
    }
    return planar::deg_to_rad(deg);
  }

  double resolution_deg() const { return rho_; }

 private:
  double rho_, per_rho_;
  bool rounds_;
};

}  // namespace setloc::sim
