// Outward-rounded interval arithmetic: the one header that owns Boost.Interval.
//
// Contract: for every operation op and every x in [x], y in [y] (real numbers),
// op(x, y) lies in [op]([x], [y]). The arithmetic rounds to nearest (in whatever
// mode the thread happens to be: any IEEE mode is within one ulp) and then steps
// one ulp outward, so it needs no global rounding mode, holds in every thread
// (TBB workers included) and survives -O3. sin, cos, atan2, atan, asin and acos
// are the project's own: monotonic pieces, extrema at multiples of pi/2, libm
// evaluated in round-to-nearest and widened by kLibmWidenUlps (assumption A1 in
// docs/guarantee.md, checked against 113-bit references by tests/interval_*).
#pragma once

#if defined(__FAST_MATH__)
#error "setloc's interval guarantee does not hold under -ffast-math"
#endif
#if defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ != 0
#error "setloc needs FLT_EVAL_METHOD == 0 (SSE2 doubles, no x87 excess precision)"
#endif

#include <bit>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <limits>

#include <boost/numeric/interval.hpp>

namespace setloc {

namespace detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The next double above / below x; NaN maps to the safe infinity so that an
// undefined product (0 * inf) widens to the whole line instead of "empty".
inline double next_up(double x) noexcept {
  if (!(x < kInf)) return x == x ? x : kInf;
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  auto bits = std::bit_cast<std::uint64_t>(x);
  bits = x > 0.0 ? bits + 1 : bits - 1;
  return std::bit_cast<double>(bits);
}

inline double next_down(double x) noexcept {
  if (!(x > -kInf)) return x == x ? x : -kInf;
  if (x == 0.0) return -std::numeric_limits<double>::denorm_min();
  auto bits = std::bit_cast<std::uint64_t>(x);
  bits = x > 0.0 ? bits - 1 : bits + 1;
  return std::bit_cast<double>(bits);
}

// Boost.Interval rounding policy: compute in the current mode, step outward.
// Exact results are widened too; the cost is one ulp, the gain is that no
// operation has to know which mode the thread is in.
struct OutwardRounding {
  template <class U>
  double conv_down(U const& v) {
    return next_down(static_cast<double>(v));
  }
  template <class U>
  double conv_up(U const& v) {
    return next_up(static_cast<double>(v));
  }
  double add_down(double x, double y) { return next_down(x + y); }
  double add_up(double x, double y) { return next_up(x + y); }
  double sub_down(double x, double y) { return next_down(x - y); }
  double sub_up(double x, double y) { return next_up(x - y); }
  double mul_down(double x, double y) { return next_down(x * y); }
  double mul_up(double x, double y) { return next_up(x * y); }
  double div_down(double x, double y) { return next_down(x / y); }
  double div_up(double x, double y) { return next_up(x / y); }
  double sqrt_down(double x) { return x <= 0.0 ? 0.0 : next_down(std::sqrt(x)); }
  double sqrt_up(double x) { return x <= 0.0 ? 0.0 : next_up(std::sqrt(x)); }
  double median(double x, double y) { return 0.5 * x + 0.5 * y; }
  double int_down(double x) { return std::floor(x); }
  double int_up(double x) { return std::ceil(x); }
  double force_rounding(double x) { return x; }
};

using BoostInterval = boost::numeric::interval<
    double, boost::numeric::interval_lib::policies<
                OutwardRounding, boost::numeric::interval_lib::checking_base<double>>>;

}  // namespace detail

// Ulps by which a libm result (round-to-nearest) is widened on each side.
// glibc documents <= 1 ulp for sin, cos, atan, atan2, asin, acos on x86-64;
// assumption A1 is "<= 2 ulp", and the widening doubles that.
inline constexpr int kLibmWidenUlps = 4;

// A closed interval [lo, hi] of reals, or the empty set. Default: [0, 0].
class Interval {
 public:
  Interval() = default;
  // Two doubles: copies cannot throw. Saying so lets containers of types that hold intervals
  // (a candidate with its box list) move on growth instead of copying everything.
  Interval(const Interval&) noexcept = default;
  Interval(Interval&&) noexcept = default;
  Interval& operator=(const Interval&) noexcept = default;
  Interval& operator=(Interval&&) noexcept = default;
  Interval(double v) : v_(v) {}  // NOLINT: a point is an interval
  Interval(double lo, double hi) : v_(make(lo, hi)) {}

  static Interval empty() { return Interval(detail::BoostInterval::empty()); }
  static Interval entire() { return Interval(detail::BoostInterval::whole()); }
  // The smallest interval that holds the real number written as a decimal
  // literal whose nearest double is v: [prev(v), next(v)]. Use for inputs such
  // as 0.1 whose exact value is not a double.
  static Interval around(double v) { return {detail::next_down(v), detail::next_up(v)}; }

  double lo() const { return v_.lower(); }
  double hi() const { return v_.upper(); }
  bool is_empty() const { return !(v_.lower() <= v_.upper()); }
  bool is_degenerate() const { return v_.lower() == v_.upper(); }
  bool is_bounded() const { return std::isfinite(lo()) && std::isfinite(hi()); }
  // Widths and midpoints are approximate (round to nearest): for bisection
  // and ε tests only, never for enclosures.
  double width() const { return is_empty() ? 0.0 : hi() - lo(); }
  double mid() const { return 0.5 * lo() + 0.5 * hi(); }
  double rad() const { return 0.5 * width(); }
  double mag() const { return std::fmax(std::fabs(lo()), std::fabs(hi())); }
  double mig() const;

  bool contains(double x) const { return lo() <= x && x <= hi(); }
  bool interior_contains(double x) const { return lo() < x && x < hi(); }
  bool subset_of(const Interval& o) const {
    return is_empty() || (o.lo() <= lo() && hi() <= o.hi());
  }
  bool interior_subset_of(const Interval& o) const {
    return is_empty() || (o.lo() < lo() && hi() < o.hi());
  }
  bool intersects(const Interval& o) const {
    return !is_empty() && !o.is_empty() && lo() <= o.hi() && o.lo() <= hi();
  }
  friend bool operator==(const Interval& a, const Interval& b) {
    return (a.is_empty() && b.is_empty()) || (a.lo() == b.lo() && a.hi() == b.hi());
  }

  Interval operator-() const { return Interval(-v_); }
  friend Interval operator+(const Interval& a, const Interval& b) { return Interval(a.v_ + b.v_); }
  friend Interval operator-(const Interval& a, const Interval& b) { return Interval(a.v_ - b.v_); }
  friend Interval operator*(const Interval& a, const Interval& b) { return Interval(a.v_ * b.v_); }
  // x / [0, 0] is the whole line, not empty: as the limit of x / y for y -> 0
  // it may be anything, and an empty result from non-empty operands would
  // read as "no solution" (Boost returns empty there).
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (b.lo() == 0.0 && b.hi() == 0.0 && !a.is_empty()) return entire();
    return Interval(a.v_ / b.v_);
  }
  Interval& operator+=(const Interval& o) { return *this = *this + o; }
  Interval& operator-=(const Interval& o) { return *this = *this - o; }
  Interval& operator*=(const Interval& o) { return *this = *this * o; }
  Interval& operator/=(const Interval& o) { return *this = *this / o; }

  friend Interval sqr(const Interval& a) { return Interval(boost::numeric::square(a.v_)); }
  // sqrt of the non-negative part: sqrt([-1, 4]) = [0, 2]; empty below zero.
  friend Interval sqrt(const Interval& a) { return Interval(boost::numeric::sqrt(a.v_)); }
  friend Interval abs(const Interval& a) { return Interval(boost::numeric::abs(a.v_)); }
  friend Interval min(const Interval& a, const Interval& b) {
    return Interval(boost::numeric::min(a.v_, b.v_));
  }
  friend Interval max(const Interval& a, const Interval& b) {
    return Interval(boost::numeric::max(a.v_, b.v_));
  }
  friend Interval intersect(const Interval& a, const Interval& b) {
    return Interval(boost::numeric::intersect(a.v_, b.v_));
  }
  friend Interval hull(const Interval& a, const Interval& b) {
    return Interval(boost::numeric::hull(a.v_, b.v_));
  }

 private:
  explicit Interval(const detail::BoostInterval& v) : v_(v) {}
  static detail::BoostInterval make(double lo, double hi) {
    if (!(lo <= hi)) return detail::BoostInterval::empty();
    return {lo, hi, true};
  }
  detail::BoostInterval v_;
};

// Numbers read from text (a scene's JSON, a CSV row): the parser gives the
// double nearest the decimal (0.3 becomes 0.299999999999999988898), within
// half an ulp of it (assumption A5 in docs/guarantee.md); these enclose the
// decimal itself, one ulp either side.
// decimal(v): the decimal whose nearest double is v.
inline Interval decimal(double v) { return Interval::around(v); }
// decimal_bound(b): [-b, b] for a bound b >= 0 given as a decimal.
inline Interval decimal_bound(double b) {
  const double u = detail::next_up(b);
  return {-u, u};
}
// decimal_mod(v, period): the decimal nearest v reduced modulo period (an
// angle in degrees, say). fmod is exact, but the decimal may differ from v
// by half an ulp of v, which for a large v is more than an ulp of the result.
Interval decimal_mod(double v, double period);

// Namespace-scope declarations of the friends above, so that qualified calls
// (setloc::hull) find them too.
Interval sqr(const Interval& a);
Interval sqrt(const Interval& a);
Interval abs(const Interval& a);
Interval min(const Interval& a, const Interval& b);
Interval max(const Interval& a, const Interval& b);
Interval intersect(const Interval& a, const Interval& b);
Interval hull(const Interval& a, const Interval& b);

inline double Interval::mig() const {
  if (is_empty()) return 0.0;
  if (lo() <= 0.0 && 0.0 <= hi()) return 0.0;
  return std::fmin(std::fabs(lo()), std::fabs(hi()));
}

std::ostream& operator<<(std::ostream& os, const Interval& x);

// Enclosures of constants.
Interval pi();
Interval half_pi();
Interval two_pi();
Interval deg_to_rad(const Interval& degrees);
Interval arcsec_to_rad(const Interval& arcseconds);

// Rigorous elementary functions (see the contract at the top).
Interval sin(const Interval& x);
Interval cos(const Interval& x);
Interval atan(const Interval& x);
Interval asin(const Interval& x);  // of the part inside [-1, 1]
Interval acos(const Interval& x);  // of the part inside [-1, 1]
// The range of atan2(y, x) over the box [y] x [x], in [-pi, pi]. A box that
// holds the origin or meets the negative x axis from both sides gives [-pi, pi].
Interval atan2(const Interval& y, const Interval& x);

// Runtime check of the build's floating-point assumptions (no flush-to-zero,
// no excess precision, widening effective). False means no result of this
// library can be trusted on this thread; message says why.
bool interval_self_check(const char** message = nullptr);

}  // namespace setloc
