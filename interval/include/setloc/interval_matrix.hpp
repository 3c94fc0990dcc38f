// Interval vectors and matrices on Eigen: Eigen::Matrix<Interval, R, C> with the
// NumTraits Eigen needs for a custom scalar. Eigen's coefficient loops (sums,
// products, dot, cross, transpose) call Interval's own operators, each rounded
// outward, so every result encloses the exact one; no packet (SIMD) path exists
// for this scalar. Widths, norms and comparisons are not offered: they are not
// enclosures.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "setloc/eigen.hpp"
#include "setloc/interval.hpp"

namespace Eigen {

template <>
struct NumTraits<setloc::Interval> : GenericNumTraits<setloc::Interval> {
  using Real = setloc::Interval;
  using NonInteger = setloc::Interval;
  using Nested = setloc::Interval;
  using Literal = setloc::Interval;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 4,
    MulCost = 8,
  };
  static inline Real epsilon() { return setloc::Interval(0.0); }
  static inline Real dummy_precision() { return setloc::Interval(0.0); }
  static inline int digits10() { return 0; }
};

}  // namespace Eigen

namespace setloc {

using IVector3 = Eigen::Matrix<Interval, 3, 1>;
using IMatrix3 = Eigen::Matrix<Interval, 3, 3>;

// The point p as a degenerate interval vector.
inline IVector3 ivector(const Eigen::Vector3d& p) { return p.cast<Interval>(); }

// A point read from a file: each coordinate the decimal it was written as
// (Interval::around).
inline IVector3 decimal_vector(const Eigen::Vector3d& p) {
  return {decimal(p[0]), decimal(p[1]), decimal(p[2])};
}

// |v|^2 = v_0^2 + v_1^2 + v_2^2, each square tight (sqr, not v_i * v_i).
inline Interval squared_norm(const IVector3& v) { return sqr(v[0]) + sqr(v[1]) + sqr(v[2]); }

// v / |v|, each component also kept within [-1, 1] (true of a unit vector).
inline IVector3 normalized(const IVector3& v) {
  const Interval n = sqrt(squared_norm(v));
  const Interval unit(-1.0, 1.0);
  return {intersect(v[0] / n, unit), intersect(v[1] / n, unit), intersect(v[2] / n, unit)};
}

// y [v] for a point y: the bounds of Interval(y) * v, bit for bit (the same rounded products of
// the same operands, Boost's case for a degenerate factor), without the sign cases a product of
// two intervals goes through. Empty when v is, or y is NaN; [0, 0] when y or v is zero.
inline Interval scale(double y, const Interval& v) {
  if (std::isnan(y) || v.is_empty()) return Interval::empty();
  if (y == 0.0 || (v.lo() == 0.0 && v.hi() == 0.0)) return Interval(0.0);
  if (y > 0.0) return {detail::next_down(y * v.lo()), detail::next_up(y * v.hi())};
  return {detail::next_down(y * v.hi()), detail::next_up(y * v.lo())};
}

// Y [v] and Y [M] for a point matrix Y: Y.cast<Interval>() * v and * M bit for bit (each
// coefficient the sum Eigen forms, p0 + (p1 + p2), of products by scale()). The Krawczyk
// test's preconditioned products (certificate.cpp).
inline IVector3 point_times(const Eigen::Matrix3d& Y, const IVector3& v) {
  IVector3 out;
  for (int r = 0; r < 3; ++r)
    out[r] = scale(Y(r, 0), v[0]) + (scale(Y(r, 1), v[1]) + scale(Y(r, 2), v[2]));
  return out;
}
inline IMatrix3 point_times(const Eigen::Matrix3d& Y, const IMatrix3& M) {
  IMatrix3 out;
  for (int c = 0; c < 3; ++c) out.col(c) = point_times(Y, IVector3(M.col(c)));
  return out;
}

// Whether every coefficient of m holds the matching coefficient of x.
template <typename Derived, typename Other>
bool contains(const Eigen::MatrixBase<Derived>& m, const Eigen::MatrixBase<Other>& x) {
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (!m(i, j).contains(x(i, j))) return false;
  return true;
}

}  // namespace setloc
