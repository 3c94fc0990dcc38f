#include "setloc/interval.hpp"

#include <cfenv>
#include <cmath>
#include <ostream>

namespace setloc {
namespace {

using detail::kInf;
using detail::next_down;
using detail::next_up;

// RN(pi) is below pi; its successor is above.
constexpr double kPiLo = 0x1.921fb54442d18p+1;
constexpr double kPiHi = 0x1.921fb54442d19p+1;
// Beyond this magnitude sin and cos answer [-1, 1]: the multiples of pi/2 near
// the argument are then too coarsely known to be worth separating.
constexpr double kTrigMaxArg = 0x1p30;

// libm is only trusted in round-to-nearest (assumption A1); the basic
// operations do not care. Restores the caller's mode on exit.
class NearestRounding {
 public:
  NearestRounding() : saved_(std::fegetround()) {
    if (saved_ != FE_TONEAREST) std::fesetround(FE_TONEAREST);
  }
  ~NearestRounding() {
    if (saved_ != FE_TONEAREST) std::fesetround(saved_);
  }
  NearestRounding(const NearestRounding&) = delete;
  NearestRounding& operator=(const NearestRounding&) = delete;

 private:
  int saved_;
};

double widen_down(double v) {
  for (int i = 0; i < kLibmWidenUlps; ++i) v = next_down(v);
  return v;
}
double widen_up(double v) {
  for (int i = 0; i < kLibmWidenUlps; ++i) v = next_up(v);
  return v;
}

Interval clamp(const Interval& v, double lo, double hi) {
  return {std::fmax(v.lo(), lo), std::fmin(v.hi(), hi)};
}

// A libm value f(x), widened to an enclosure of the exact f(x).
template <class F>
Interval libm_enclosure(F f, double x) {
  const double v = f(x);
  return {widen_down(v), widen_up(v)};
}

// Does [a, b] possibly hold the point (2m + s) * pi/2 for some integer m, and
// with which parity of m? Bit 0 of the result: an even m; bit 1: an odd m.
// Conservative: a point reported absent is certainly absent.
unsigned extrema_in(double a, double b, int s) {
  const Interval hp = half_pi();
  // (2m + s) pi/2 = (m + s/2) pi; the margin of 2 absorbs the rounding of a / pi.
  const double m_lo = std::floor(a / kPiLo - 0.5 * s) - 2.0;
  const double m_hi = std::ceil(b / kPiLo - 0.5 * s) + 2.0;
  unsigned found = 0;
  for (double m = m_lo; m <= m_hi; m += 1.0) {
    const Interval point = Interval(2.0 * m + s) * hp;
    if (point.hi() < a || point.lo() > b) continue;
    found |= (std::fmod(std::fabs(m), 2.0) == 0.0) ? 1u : 2u;
  }
  return found;
}

// sin (s = 1) or cos (s = 0) of [a, b]: maxima at (2m + s) pi/2 with m even,
// minima with m odd, monotonic in between.
template <class F>
Interval periodic(const Interval& x, F f, int s) {
  if (x.is_empty()) return Interval::empty();
  const double a = x.lo();
  const double b = x.hi();
  if (!std::isfinite(a) || !std::isfinite(b) || b - a >= 6.28 || std::fabs(a) > kTrigMaxArg ||
      std::fabs(b) > kTrigMaxArg) {
    return {-1.0, 1.0};
  }
  const NearestRounding rn;
  Interval r = hull(libm_enclosure(f, a), libm_enclosure(f, b));
  const unsigned ext = extrema_in(a, b, s);
  double lo = r.lo();
  double hi = r.hi();
  if (ext & 1u) hi = 1.0;
  if (ext & 2u) lo = -1.0;
  return clamp(Interval(lo, hi), -1.0, 1.0);
}

}  // namespace

std::ostream& operator<<(std::ostream& os, const Interval& x) {
  if (x.is_empty()) return os << "[empty]";
  return os << '[' << x.lo() << ", " << x.hi() << ']';
}

Interval pi() { return {kPiLo, kPiHi}; }
Interval half_pi() { return {0.5 * kPiLo, 0.5 * kPiHi}; }
Interval two_pi() { return {2.0 * kPiLo, 2.0 * kPiHi}; }

Interval deg_to_rad(const Interval& degrees) { return degrees * (pi() / Interval(180.0)); }
Interval arcsec_to_rad(const Interval& arcseconds) {
  return arcseconds * (pi() / Interval(648000.0));
}

Interval decimal_mod(double v, double period) {
  if (!std::isfinite(v)) return Interval::entire();
  const double r = std::fmod(v, period);
  const double a = std::fabs(v);
  const double ulp = next_up(a) - a;  // exact: neighbours differ by a power of two
  return Interval(r) + Interval(-ulp, ulp);
}

Interval sin(const Interval& x) {
  return periodic(
      x, [](double v) { return std::sin(v); }, 1);
}

Interval cos(const Interval& x) {
  return periodic(
      x, [](double v) { return std::cos(v); }, 0);
}

Interval atan(const Interval& x) {
  if (x.is_empty()) return Interval::empty();
  const NearestRounding rn;
  const double lim = half_pi().hi();
  const double lo = x.lo() == -kInf ? -lim : widen_down(std::atan(x.lo()));
  const double hi = x.hi() == kInf ? lim : widen_up(std::atan(x.hi()));
  return clamp(Interval(lo, hi), -lim, lim);
}

Interval asin(const Interval& x) {
  const Interval d = intersect(x, Interval(-1.0, 1.0));
  if (d.is_empty()) return Interval::empty();
  const NearestRounding rn;
  const double lim = half_pi().hi();
  return clamp(Interval(widen_down(std::asin(d.lo())), widen_up(std::asin(d.hi()))), -lim, lim);
}

Interval acos(const Interval& x) {
  const Interval d = intersect(x, Interval(-1.0, 1.0));
  if (d.is_empty()) return Interval::empty();
  const NearestRounding rn;
  return clamp(Interval(widen_down(std::acos(d.hi())), widen_up(std::acos(d.lo()))), 0.0, kPiHi);
}

Interval atan2(const Interval& y, const Interval& x) {
  if (y.is_empty() || x.is_empty()) return Interval::empty();
  const Interval whole(-kPiHi, kPiHi);
  // The origin, or a box that straddles the cut along the negative x axis.
  if (x.lo() <= 0.0 && y.lo() <= 0.0 && y.hi() >= 0.0) {
    if (x.lo() < 0.0 && y.lo() < 0.0) return whole;  // meets the cut from below
    if (x.hi() >= 0.0) return whole;                 // holds the origin
  }
  const NearestRounding rn;
  // Away from the origin and the cut, the directions of a box form an arc
  // spanned by its corners. y.lo() == 0 with x < 0 is the angle pi (the
  // cut belongs to the upper side, as in atan2(+0, x < 0)).
  const double ylo = y.lo() == 0.0 ? 0.0 : y.lo();  // -0 -> +0
  const double ys[2] = {ylo, y.hi()};
  const double xs[2] = {x.lo(), x.hi()};
  double lo = kInf;
  double hi = -kInf;
  for (double yy : ys) {
    for (double xx : xs) {
      const double v = std::atan2(yy, xx);
      if (v != v) return whole;
      lo = std::fmin(lo, widen_down(v));
      hi = std::fmax(hi, widen_up(v));
    }
  }
  return clamp(Interval(lo, hi), -kPiHi, kPiHi);
}

bool interval_self_check(const char** message) {
  auto fail = [message](const char* why) {
    if (message) *message = why;
    return false;
  };
  // volatile keeps the compiler from folding the checks at build time: they
  // must run on this thread's floating-point unit.
  volatile double tiny = 0x1p-1060;
  volatile double one = 1.0;
  volatile double eps = 0x1p-60;
  volatile double half_ulp = 0x1p-53;
  if (!(tiny * one > 0.0)) return fail("subnormals are flushed to zero (FTZ/DAZ is on)");
  // 1 + 2^-53 is no double: the sum rounds to 1 or to 1 + 2^-52 in every mode, so 2^-53 comes
  // back only from a sum kept wider than a double.
  const double sum = one + half_ulp;
  if (sum - one == half_ulp) return fail("excess precision: sums are kept wider than doubles");
  // 1 + 2^-60 lies strictly between 1 and its successor, 1 - 2^-60 between 1 and its predecessor:
  // an enclosure of each reaches the double on either side, in whatever mode the caller left (the
  // upward mode rounds the sum itself up to the successor, and one step down is then exactly 1).
  const Interval s = Interval(one) + Interval(eps);
  const Interval d = Interval(one) - Interval(eps);
  if (!(s.lo() <= 1.0 && s.hi() >= 0x1.0000000000001p0 && d.lo() <= 0x1.fffffffffffffp-1 &&
        d.hi() >= 1.0))
    return fail("outward rounding of addition is not effective");
  // (1 + 2^-30)(1 - 2^-30) = 1 - 2^-60 lies strictly between 1 and its predecessor, so an
  // enclosure reaches both in every mode (volatile operands: no product folded at build time in
  // the nearest mode).
  volatile double above_one = 1.0 + 0x1p-30, below_one = 1.0 - 0x1p-30;
  const Interval p = Interval(above_one) * Interval(below_one);
  if (!(p.lo() <= 0x1.fffffffffffffp-1 && p.hi() >= 1.0))
    return fail("outward rounding of products is not effective");
  const double near_half_pi = one * 0x1.921fb54442d18p+0;  // RN(pi/2) < pi/2
  const Interval c = cos(Interval(near_half_pi));
  if (!(c.lo() > 0.0 && c.lo() < std::cos(near_half_pi) && c.hi() > std::cos(near_half_pi)))
    return fail("cos near pi/2 lost its enclosure");
  if (message) *message = "ok";
  return true;
}

}  // namespace setloc
