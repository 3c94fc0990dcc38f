// The closed forms are written with the sines of the angles between the lines of
// sight, as in Kelly's Figs. 4 and 5, so that they are an independent check of the
// determinant of the analytic Jacobian rather than the same cofactor sum. A sine is
// taken from the cross product of the two sight vectors, not as sin(angle2 - angle1):
// on the line through two beacons the cross product is 0, where sin(pi) is 1.2e-16 and
// the pixels between the beacons would read 8e15 instead of singular.
#include "setloc/gdop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "setloc/planar/covariance.hpp"

namespace setloc::gdop {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Sight {
  double dx, dy;  // robot -> beacon in the world frame
  double range;
};

Sight sight(const Point2& b, const Point2& p) {
  const double dx = b.x - p.x, dy = b.y - p.y;
  return {dx, dy, std::hypot(dx, dy)};
}

// sin(angle of b - angle of a), for sights of nonzero range: the cross product of the unit
// vectors (each component at most 1, so no overflow at any range a double holds).
double sine(const Sight& a, const Sight& b) {
  return (a.dx / a.range) * (b.dy / b.range) - (a.dy / a.range) * (b.dx / b.range);
}

double inverse_abs(double numerator, double denominator) {
  if (denominator == 0.0 || !std::isfinite(denominator) || !std::isfinite(numerator)) return kInf;
  return numerator / std::fabs(denominator);
}

// z = h(state) of a model; state (x, y, theta), theta the heading (used by
// kTriangulation only; the known heading of kBearing is 0 without loss).
Eigen::Vector3d measure(Model model, const planar::Beacons& b, const Eigen::Vector3d& s) {
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const int n = beacons_used(model);
  for (int i = 0; i < n; ++i) {
    const double dx = b[i].x - s.x(), dy = b[i].y - s.y();
    switch (model) {
      case Model::kRange:
        z(i) = std::hypot(dx, dy);
        break;
      case Model::kBearing:
        z(i) = std::atan2(dy, dx);
        break;
      case Model::kTriangulation:
        z(i) = std::atan2(dy, dx) - s.z();
        break;
    }
  }
  return z;
}

double scene_scale(const planar::Beacons& b, int n) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) s = std::max(s, std::hypot(b[i].x - b[j].x, b[i].y - b[j].y));
  }
  return s;
}

template <typename Matrix>
double lu_gdop(const Matrix& h) {
  if (!h.allFinite()) return kInf;
  const double det = Eigen::PartialPivLU<Matrix>(h).determinant();
  return inverse_abs(1.0, det);
}

}  // namespace

const char* to_string(Model m) {
  switch (m) {
    case Model::kRange:
      return "range";
    case Model::kBearing:
      return "bearing";
    case Model::kTriangulation:
      return "triangulation";
  }
  return "?";
}

double range_gdop(const Point2& b1, const Point2& b2, const Point2& p) {
  const Sight s1 = sight(b1, p), s2 = sight(b2, p);
  if (s1.range == 0.0 || s2.range == 0.0) return kInf;
  return inverse_abs(1.0, sine(s1, s2));
}

double bearing_gdop(const Point2& b1, const Point2& b2, const Point2& p) {
  const Sight s1 = sight(b1, p), s2 = sight(b2, p);
  if (s1.range == 0.0 || s2.range == 0.0) return kInf;
  return inverse_abs(s1.range * s2.range, sine(s1, s2));
}

double triangulation_gdop(const planar::Beacons& b, const Point2& p) {
  const Sight s1 = sight(b[0], p), s2 = sight(b[1], p), s3 = sight(b[2], p);
  if (s1.range == 0.0 || s2.range == 0.0 || s3.range == 0.0) return kInf;
  const double d = s3.range * sine(s1, s2) + s1.range * sine(s2, s3) + s2.range * sine(s3, s1);
  return inverse_abs(s1.range * s2.range * s3.range, d);
}

Eigen::Matrix2d range_jacobian(const Point2& b1, const Point2& b2, const Point2& p) {
  Eigen::Matrix2d h;
  const Point2* b[2] = {&b1, &b2};
  for (int i = 0; i < 2; ++i) {
    const double dx = p.x - b[i]->x, dy = p.y - b[i]->y;
    const double r = std::hypot(dx, dy);
    h(i, 0) = dx / r;
    h(i, 1) = dy / r;
  }
  return h;
}

Eigen::Matrix2d bearing_jacobian(const Point2& b1, const Point2& b2, const Point2& p) {
  Eigen::Matrix2d h;
  const Point2* b[2] = {&b1, &b2};
  for (int i = 0; i < 2; ++i) {
    const double dx = b[i]->x - p.x, dy = b[i]->y - p.y;
    const double r2 = dx * dx + dy * dy;
    h(i, 0) = dy / r2;
    h(i, 1) = -dx / r2;
  }
  return h;
}

Eigen::Matrix3d finite_difference_jacobian(Model model, const planar::Beacons& b, const Point2& p,
                                           double step) {
  const int n = beacons_used(model);
  const double scale = scene_scale(b, n);
  const Eigen::Vector3d s(p.x, p.y, 0.0);
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  const int columns = model == Model::kTriangulation ? 3 : 2;
  for (int j = 0; j < columns; ++j) {
    const double e = j == 2 ? step / scale : step;
    Eigen::Vector3d plus = s, minus = s;
    plus(j) += e;
    minus(j) -= e;
    const Eigen::Vector3d zp = measure(model, b, plus), zm = measure(model, b, minus);
    for (int i = 0; i < n; ++i) {
      const double dz = model == Model::kRange ? zp(i) - zm(i) : planar::wrap_angle(zp(i) - zm(i));
      h(i, j) = dz / (2.0 * e);
    }
  }
  return h;
}

double determinant_gdop(const Eigen::Matrix2d& h) { return lu_gdop(h); }
double determinant_gdop(const Eigen::Matrix3d& h) { return lu_gdop(h); }

double model_gdop(Model model, const planar::Beacons& b, const Point2& p) {
  switch (model) {
    case Model::kRange:
      return range_gdop(b[0], b[1], p);
    case Model::kBearing:
      return bearing_gdop(b[0], b[1], p);
    case Model::kTriangulation:
      return triangulation_gdop(b, p);
  }
  return kInf;
}

Precision model_precision(Model model, const planar::Beacons& b, const Point2& p, double sigma) {
  // sqrt(C_ii) = sigma |row i of H^-1|.
  constexpr Precision kSingular{kInf, kInf};
  if (model == Model::kTriangulation) {
    const Eigen::Matrix3d h = planar::bearing_jacobian(b, p.x, p.y);
    if (!h.allFinite()) return kSingular;
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(h);
    const double det = lu.determinant();
    if (det == 0.0 || !std::isfinite(det)) return kSingular;
    const Eigen::Matrix3d inv = lu.inverse();
    if (!inv.allFinite()) return kSingular;
    return {sigma * inv.topRows<2>().norm(), sigma * inv.row(2).norm()};
  }
  const Eigen::Matrix2d h =
      model == Model::kRange ? range_jacobian(b[0], b[1], p) : bearing_jacobian(b[0], b[1], p);
  if (!h.allFinite()) return kSingular;
  const double det = h.determinant();
  if (det == 0.0 || !std::isfinite(det)) return kSingular;
  const Eigen::Matrix2d inv = h.inverse();
  if (!inv.allFinite()) return kSingular;
  return {sigma * inv.norm(), 0.0};
}

}  // namespace setloc::gdop
