// Instrument angle conventions: a theodolite's horizontal direction hz and
// vertical angle v, in its unit and sense, as enclosures of the sensor-frame
// azimuth = atan2(yS, xS) and elevation = atan(zS / hypot(xS, yS)) in radians:
// azimuth = +-(hz - hz_zero) (ccw: +, cw: -), elevation = v or a quarter turn - v
// (zenith). Face II readings (zenith beyond half a turn) are reduced to face I:
// v -> full turn - v, hz -> hz + half a turn. Every reading is the decimal it
// was written as (A5 in docs/guarantee.md); every unit constant is an interval.
#pragma once

#include <optional>
#include <string>

#include "setloc/interval.hpp"

namespace setloc {

enum class AngleUnit { kDeg, kGon, kRad, kMil, kDms };  // dms: DDD.MMSS (seconds may have decimals)
enum class HorizontalSense { kCcw, kCw };
enum class VerticalAngle { kElevation, kZenith };

struct AngleConventions {
  AngleUnit unit = AngleUnit::kDeg;
  HorizontalSense horizontal = HorizontalSense::kCcw;
  VerticalAngle vertical = VerticalAngle::kElevation;
  double hz_zero = 0.0;  // hz of the sensor's x axis, in unit
};

// The largest magnitude an angle reading may have, in any unit (10^15; 3.6 * 10^14 degrees is 10^12
// turns): no instrument counts that many turns, and a double so large is known only to 1/8 of its
// unit or worse, so that a reading beyond, as 1e20 degrees (known to +-16 384 degrees), would carry
// no information but cost the whole box budget. Refused with kAngleReadingTooLarge.
inline constexpr double kMaxAngleReading = 1e15;
inline constexpr const char* kAngleReadingTooLarge =
    "magnitude above 1e15: no reading counts that many turns, and a double so large is known "
    "only to 1/8 of its unit or worse";

// Throws InvalidInput(what, ...) unless x is finite and within kMaxAngleReading of 0.
void require_angle_reading(double x, const std::string& what);

// A reading (hz, v) in the scene's AngleConventions.
struct Reading {
  double hz = 0.0;
  double v = 0.0;
};

// Sensor-frame azimuth and elevation in radians; the elevation is not clipped.
struct ReadingBox {
  Interval azimuth;
  Interval elevation;
};

// The reading's directions, without error bounds. Throws InvalidInput (where,
// why) for a non-finite value or a dms value whose minutes or seconds reach 60.
ReadingBox reading_box(const Reading& r, const AngleConventions& c);

// The decimal x written in unit, in radians.
Interval angle_to_rad(double x, AngleUnit unit);

// A datasheet standard deviation's unit and the radians in one of it.
enum class SigmaUnit { kArcsec, kMgon, kMrad };
Interval sigma_unit_to_rad(SigmaUnit unit);

struct AngleSigma {
  double hz = 0.0;
  double v = 0.0;
  SigmaUnit unit = SigmaUnit::kArcsec;
};

// Names as the scene writes them ("gon", "cw", "zenith", "mgon").
std::optional<AngleUnit> angle_unit_from(const std::string& name);
std::optional<SigmaUnit> sigma_unit_from(const std::string& name);
const char* to_string(AngleUnit unit);
const char* to_string(SigmaUnit unit);

}  // namespace setloc
