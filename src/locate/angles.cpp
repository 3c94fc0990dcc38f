#include "setloc/angles.hpp"

#include <algorithm>
#include <cmath>

#include "setloc/error.hpp"

namespace setloc {
namespace {

struct UnitDomain {
  Interval turn;            // a full turn, in the unit (degrees for dms)
  Interval to_rad;          // radians in one unit
  double exact_turn = 0.0;  // the turn as a double when it is one (0 for rad and dms)
};

UnitDomain domain(AngleUnit unit) {
  switch (unit) {
    case AngleUnit::kDeg:
      return {Interval(360.0), pi() / Interval(180.0), 360.0};
    case AngleUnit::kDms:
      return {Interval(360.0), pi() / Interval(180.0), 0.0};
    case AngleUnit::kGon:
      return {Interval(400.0), pi() / Interval(200.0), 400.0};
    case AngleUnit::kMil:
      return {Interval(6400.0), pi() / Interval(3200.0), 6400.0};
    case AngleUnit::kRad:
      break;
  }
  return {two_pi(), Interval(1.0), 0.0};
}

// DDD.MMSS: only the valid values of the decimal's enclosure are kept (minutes and seconds below
// 60; the reading written was one of them):
// - a valid value lies at least 0.404 (of a degree, of a minute) below the next whole one (its
//   fraction is at most .5959...), so while the enclosure is narrower than that (checked: 0.40),
//   its part below the whole degree or minute at its top holds no valid value and is dropped;
// - its part at 60 minutes or more, or 60 seconds or more, holds none either and is dropped;
// - what is left is refused when every value of it has 60 minutes or more, or seconds within
//   1e-6 of 60 or more (no instrument resolves a micro-second of arc).
// A reading so large that the enclosure is wider (from 2^44, about 1.8e13) is refused: its decimal
// cannot tell the minutes and seconds apart.
Interval dms_to_deg(double x, const char* what) {
  const double a = std::fabs(x);
  Interval t = decimal(a);
  constexpr double kSplit = 0.40;
  const auto too_wide = [&](const Interval& v) {
    if (!(v.width() < kSplit))
      throw InvalidInput(what,
                         "a DDD.MMSS reading this large cannot tell its minutes and seconds "
                         "apart (its decimal's precision): give it in degrees");
  };
  too_wide(t);
  const double degrees = std::floor(t.hi());
  t = intersect(t, Interval(degrees, t.hi()));
  Interval m = (t - Interval(degrees)) * Interval(100.0);
  too_wide(m);
  const double m_read = m.mid();  // the minutes as the reading reads, for the message
  if (m.lo() >= 60.0) throw InvalidInput(what, "not a DDD.MMSS angle: 60 minutes or more");
  const double minutes = std::min(std::floor(m.hi()), 59.0);
  m = intersect(m, Interval(minutes, 60.0));
  const Interval s = (m - Interval(minutes)) * Interval(100.0);
  if (s.lo() >= 60.0 - 1e-6) {
    // Said as the reading reads: 10.60 is 60 minutes, though its enclosure dips below them.
    throw InvalidInput(what, m_read >= 60.0 - 1e-6 ? "not a DDD.MMSS angle: 60 minutes or more"
                                                   : "not a DDD.MMSS angle: 60 seconds or more");
  }
  const Interval deg = Interval(degrees) + Interval(minutes) / Interval(60.0) +
                       intersect(s, Interval(0.0, 60.0)) / Interval(3600.0);
  return x < 0.0 ? -deg : deg;
}

Interval in_unit(double x, AngleUnit unit, const char* what) {
  require_angle_reading(x, what);
  return unit == AngleUnit::kDms ? dms_to_deg(x, what) : decimal(x);
}

// v shifted by whole turns so that its midpoint lies in [lo, lo + turn):
// the same direction, still an enclosure.
Interval wrap(const Interval& v, const UnitDomain& d, double lo) {
  const double k = std::floor((v.mid() - lo) / d.turn.mid());
  return k == 0.0 ? v : v - Interval(k) * d.turn;
}

}  // namespace

void require_angle_reading(double x, const std::string& what) {
  if (!std::isfinite(x)) throw InvalidInput(what, "must be a finite number");
  if (std::fabs(x) > kMaxAngleReading) throw InvalidInput(what, kAngleReadingTooLarge);
}

Interval angle_to_rad(double x, AngleUnit unit) {
  return in_unit(x, unit, "angle") * domain(unit).to_rad;
}

ReadingBox reading_box(const Reading& r, const AngleConventions& c) {
  const UnitDomain d = domain(c.unit);
  const Interval half = d.turn * Interval(0.5);
  const Interval quarter = d.turn * Interval(0.25);
  require_angle_reading(r.hz, "hz");
  Interval hz = d.exact_turn > 0.0 ? decimal_mod(r.hz, d.exact_turn)
                                   : wrap(in_unit(r.hz, c.unit, "hz"), d, 0.0);
  Interval v = in_unit(r.v, c.unit, "v");
  if (c.vertical == VerticalAngle::kZenith) {
    if (!(v.mid() >= 0.0 && v.mid() < d.turn.mid())) v = wrap(v, d, 0.0);
    if (v.mid() > half.mid()) {  // face II
      v = d.turn - v;
      hz = hz + half;
    }
    v = quarter - v;
  } else {
    if (!(v.mid() >= -half.mid() && v.mid() < half.mid())) v = wrap(v, d, -half.mid());
    if (v.mid() > quarter.mid() || v.mid() < -quarter.mid()) {  // face II
      v = (v.mid() > 0.0 ? half : -half) - v;
      hz = hz + half;
    }
  }
  Interval azimuth = c.horizontal == HorizontalSense::kCcw ? hz : -hz;
  if (c.hz_zero != 0.0) {
    const Interval zero = in_unit(c.hz_zero, c.unit, "hz_zero");
    azimuth = c.horizontal == HorizontalSense::kCcw ? azimuth - zero : azimuth + zero;
  }
  return {azimuth * d.to_rad, v * d.to_rad};
}

Interval sigma_unit_to_rad(SigmaUnit unit) {
  switch (unit) {
    case SigmaUnit::kArcsec:
      return pi() / Interval(648000.0);
    case SigmaUnit::kMgon:
      return pi() / Interval(200000.0);
    case SigmaUnit::kMrad:
      break;
  }
  return Interval(1.0) / Interval(1000.0);
}

std::optional<AngleUnit> angle_unit_from(const std::string& name) {
  if (name == "deg") return AngleUnit::kDeg;
  if (name == "gon") return AngleUnit::kGon;
  if (name == "rad") return AngleUnit::kRad;
  if (name == "mil") return AngleUnit::kMil;
  if (name == "dms") return AngleUnit::kDms;
  return std::nullopt;
}

std::optional<SigmaUnit> sigma_unit_from(const std::string& name) {
  if (name == "arcsec") return SigmaUnit::kArcsec;
  if (name == "mgon") return SigmaUnit::kMgon;
  if (name == "mrad") return SigmaUnit::kMrad;
  return std::nullopt;
}

const char* to_string(AngleUnit unit) {
  switch (unit) {
    case AngleUnit::kDeg:
      return "deg";
    case AngleUnit::kGon:
      return "gon";
    case AngleUnit::kRad:
      return "rad";
    case AngleUnit::kMil:
      return "mil";
    case AngleUnit::kDms:
      return "dms";
  }
  return "deg";
}

const char* to_string(SigmaUnit unit) {
  switch (unit) {
    case SigmaUnit::kArcsec:
      return "arcsec";
    case SigmaUnit::kMgon:
      return "mgon";
    case SigmaUnit::kMrad:
      return "mrad";
  }
  return "arcsec";
}

}  // namespace setloc
