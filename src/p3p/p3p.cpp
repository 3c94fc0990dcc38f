#include "setloc/p3p.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Geometry>

#include "cubic.hpp"

namespace setloc {
namespace {

using p3p_detail::real_cubic_roots;

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Relative height of the world triangle (twice its area over its longest side squared) and sine
// of the angle between two bearings below which the input is degenerate: the pose is then not
// determined to any useful accuracy, so no solution is returned.
constexpr double kMinRelativeHeight = 1e-10;
constexpr double kMinBearingSine = 1e-10;
// A binary quadratic form whose discriminant is negative by less than this, relative to the
// errors its coefficients can carry (a plane off by this much, relative), is taken as a double
// root: a near-tangency must not lose its nearly double solution. A false one is rejected by the
// residual after refinement.
constexpr double kRoundingDiscriminant = 1e-7;
// A candidate is accepted when, after refinement, every distance equation holds to this,
// relative to its terms: |g_ij| <= kMaxResidual (λ_i² + λ_j² + d_ij²).
constexpr double kMaxResidual = 1e-10;
// Refinement: at most this many steps, stopping at the rounding level of the terms; damped
// steps only while the relative residual is above kDampedBelow.
constexpr int kMaxRefinementSteps = 12;
constexpr double kRoundingLevel = std::numeric_limits<double>::epsilon();
constexpr double kDampedBelow = 1e-2 * kMaxResidual;
// A generator D1 or D2 is taken as singular when its determinant (c0 or c3) is below this
// relative to the cubic's largest coefficient; a pencil member is singular when
// |det| <= kSingularMember |D|_F³.
constexpr double kSingularGenerator = 1e-12;
constexpr double kSingularMember = 1e-8;
// Two solutions closer than this (relative to the largest λ) are one.
constexpr double kSameSolution = 1e-9;
// A ray is kept when its most negative component is above -kOctantSlack times its largest.
constexpr double kOctantSlack = 1e-9;

// A plain 3-vector for the arithmetic. Eigen's SSE2 code treats a Vector3d as a packet of two
// plus a scalar, and values stored as scalars then loaded as a packet stall store forwarding:
// the solver was slower on Vector3d. (EIGEN_DONT_VECTORIZE would have to agree across all
// translation units.) Eigen types stay at the interface.
struct V3 {
  std::array<double, 3> c;

  double operator[](int i) const { return c[i]; }
  double& operator[](int i) { return c[i]; }
};

V3 from_eigen(const Vector3d& v) { return {{v[0], v[1], v[2]}}; }
V3 operator+(const V3& a, const V3& b) { return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}}; }
V3 operator-(const V3& a, const V3& b) { return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}}; }
V3 operator*(double k, const V3& a) { return {{k * a[0], k * a[1], k * a[2]}}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double squared_norm(const V3& a) { return dot(a, a); }
V3 cross(const V3& a, const V3& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
double min_coeff(const V3& a) { return std::min({a[0], a[1], a[2]}); }
double max_coeff(const V3& a) { return std::max({a[0], a[1], a[2]}); }
double max_abs_coeff(const V3& a) {
  return std::max({std::abs(a[0]), std::abs(a[1]), std::abs(a[2])});
}

// v / |v|, or 0 for v = 0.
V3 unit(const V3& v) {
  const double n2 = squared_norm(v);
  return n2 > 0.0 ? (1.0 / std::sqrt(n2)) * v : v;
}

// A vector orthogonal to the unit e, of length in [sqrt(2/3), 1].
V3 orthogonal(const V3& e) {
  const double x = std::abs(e[0]), y = std::abs(e[1]), z = std::abs(e[2]);
  V3 axis = {{0.0, 0.0, 0.0}};
  axis[x <= y && x <= z ? 0 : (y <= z ? 1 : 2)] = 1.0;
  return cross(e, axis);
}

// Upper triangle of a symmetric 3x3 matrix.
struct Sym3 {
  double xx, xy, xz, yy, yz, zz;
};

Sym3 combine(double mu, const Sym3& a, double nu, const Sym3& b) {
  return {mu * a.xx + nu * b.xx, mu * a.xy + nu * b.xy, mu * a.xz + nu * b.xz,
          mu * a.yy + nu * b.yy, mu * a.yz + nu * b.yz, mu * a.zz + nu * b.zz};
}

Sym3 cofactors(const Sym3& a) {
  return {a.yy * a.zz - a.yz * a.yz, a.xz * a.yz - a.xy * a.zz, a.xy * a.yz - a.xz * a.yy,
          a.xx * a.zz - a.xz * a.xz, a.xy * a.xz - a.xx * a.yz, a.xx * a.yy - a.xy * a.xy};
}

// Frobenius inner product <a, b> = tr(a b).
double inner(const Sym3& a, const Sym3& b) {
  return a.xx * b.xx + a.yy * b.yy + a.zz * b.zz + 2.0 * (a.xy * b.xy + a.xz * b.xz + a.yz * b.yz);
}

double max_abs(const Sym3& a) {
  return std::max({std::abs(a.xx), std::abs(a.xy), std::abs(a.xz), std::abs(a.yy), std::abs(a.yz),
                   std::abs(a.zz)});
}

V3 times(const Sym3& a, const V3& v) {
  return {{a.xx * v[0] + a.xy * v[1] + a.xz * v[2], a.xy * v[0] + a.yy * v[1] + a.yz * v[2],
           a.xz * v[0] + a.yz * v[1] + a.zz * v[2]}};
}

// The null vector of a rank-2 symmetric matrix: the largest cross product of two of its rows.
// Zero when the rows are all parallel.
V3 null_vector(const Sym3& a) {
  const V3 r0 = {{a.xx, a.xy, a.xz}}, r1 = {{a.xy, a.yy, a.yz}}, r2 = {{a.xz, a.yz, a.zz}};
  const V3 c01 = cross(r0, r1), c02 = cross(r0, r2), c12 = cross(r1, r2);
  const double n01 = squared_norm(c01), n02 = squared_norm(c02), n12 = squared_norm(c12);
  if (n01 >= n02 && n01 >= n12) return unit(c01);
  return unit(n02 >= n12 ? c02 : c12);
}

// h11 α² + 2 h12 α β + h22 β²: a conic restricted to a plane, in a basis (x, y) of it.
struct BinaryForm {
  double h11, h12, h22;

  double minus_det() const { return h12 * h12 - h11 * h22; }
  bool is_zero() const { return h11 == 0.0 && h12 == 0.0 && h22 == 0.0; }

  // Real roots, up to the errors of the restriction of `conic` to a basis x, y known to a
  // relative kRoundingDiscriminant.
  bool has_real_roots(const V3& x, const V3& y, const Sym3& conic) const {
    const double minus = minus_det();
    if (minus >= 0.0) return true;
    const double nx = squared_norm(x), ny = squared_norm(y), nxy = nx * ny;
    const double largest =
        std::max({std::abs(h11) / nx, std::abs(h12) / std::sqrt(nxy), std::abs(h22) / ny});
    const double error = kRoundingDiscriminant * max_abs(conic);
    return minus / nxy >= -error * (2.0 * largest + error);
  }

  // One (α, β) per root, free of cancellation; a double root (or a negative -det taken as
  // rounding) gives one, the larger of the two expressions.
  int null_rays(std::array<std::array<double, 2>, 2>* rays) const {
    const double minus = minus_det();
    const double r = -h12 - std::copysign(std::sqrt(std::max(0.0, minus)), h12);
    (*rays)[0] = {r, h11};
    (*rays)[1] = {h22, r};
    if (minus > 0.0) return 2;
    if (h22 * h22 > h11 * h11) (*rays)[0] = (*rays)[1];
    return 1;
  }
};

// adj(m)ᵀ: m⁻¹ = cofactor_matrix(m)ᵀ / det(m).
Matrix3d cofactor_matrix(const Matrix3d& m) {
  Matrix3d c;
  c.row(0) = m.row(1).cross(m.row(2));
  c.row(1) = m.row(2).cross(m.row(0));
  c.row(2) = m.row(0).cross(m.row(1));
  return c;
}

// The three distance equations g_k(λ) = λ_i² + λ_j² - 2 c_k λ_i λ_j - a_k, for the pairs
// k = (0,1), (0,2), (1,2).
struct DistanceEquations {
  std::array<double, 3> a;  // d_ij², normalised so that a[2], the largest, is 1
  std::array<double, 3> c;  // cos θ_ij

  V3 residual(const V3& l) const {
    return {{l[0] * l[0] + l[1] * l[1] - 2.0 * c[0] * l[0] * l[1] - a[0],
             l[0] * l[0] + l[2] * l[2] - 2.0 * c[1] * l[0] * l[2] - a[1],
             l[1] * l[1] + l[2] * l[2] - 2.0 * c[2] * l[1] * l[2] - a[2]}};
  }

  // Whether |g_k| <= tolerance (λ_i² + λ_j² + a_k) for all k: a relative backward error.
  bool within(const V3& l, const V3& r, double tolerance) const {
    const double l0 = l[0] * l[0], l1 = l[1] * l[1], l2 = l[2] * l[2];
    return std::abs(r[0]) <= tolerance * (l0 + l1 + a[0]) &&
           std::abs(r[1]) <= tolerance * (l0 + l2 + a[1]) &&
           std::abs(r[2]) <= tolerance * (l1 + l2 + a[2]);
  }

  // Replaces l by l - delta if that lowers |r|².
  bool try_step(const V3& delta, V3* l, V3* r, double* merit) const {
    const V3 next = *l - delta;
    const V3 rn = residual(next);
    const double merit_next = squared_norm(rn);
    if (!(merit_next < *merit)) return false;
    *l = next;
    *r = rn;
    *merit = merit_next;
    return true;
  }

  // Levenberg-Marquardt, (JᵀJ + μ I) δ = Jᵀ r, with μ from tiny to large until |r|² decreases.
  bool damped_step(V3* l, V3* r, double* merit) const {
    const V3& x = *l;
    Matrix3d j;                                        // the Jacobian, halved
    j << x[0] - c[0] * x[1], x[1] - c[0] * x[0], 0.0,  //
        x[0] - c[1] * x[2], 0.0, x[2] - c[1] * x[0],   //
        0.0, x[1] - c[2] * x[2], x[2] - c[2] * x[1];
    const Matrix3d jtj = j.transpose() * j;
    const Vector3d jtr = 0.5 * (j.transpose() * Vector3d((*r)[0], (*r)[1], (*r)[2]));
    for (double damping = 1e-12; damping <= 1.0; damping *= 1e3) {
      const Matrix3d m = jtj + (damping * jtj.trace()) * Matrix3d::Identity();
      const double dm = m.determinant();
      if (!(dm > 0.0)) continue;
      const Vector3d delta = (1.0 / dm) * (cofactor_matrix(m).transpose() * jtr);
      if (try_step(from_eigen(delta), l, r, merit)) return true;
    }
    return false;
  }

  // Newton on the 3x3 system (the paper's Gauss-Newton), while it lowers |r|². Near a double
  // root the Jacobian is nearly singular and the Newton step is dominated by rounding along its
  // null direction: if the residual is then still too large to accept, Levenberg-Marquardt steps
  // take over. Returns the residual.
  V3 refine(V3* l) const {
    V3 r = residual(*l);
    double merit = squared_norm(r);
    for (int step = 0; step < kMaxRefinementSteps && !within(*l, r, kRoundingLevel); ++step) {
      const V3& x = *l;
      // The Jacobian, halved: rows (p q 0), (s 0 u), (0 v w).
      const double p = x[0] - c[0] * x[1], q = x[1] - c[0] * x[0];
      const double s = x[0] - c[1] * x[2], u = x[2] - c[1] * x[0];
      const double v = x[1] - c[2] * x[2], w = x[2] - c[2] * x[1];
      const double det = -(p * u * v + q * s * w);
      if (std::abs(det) > 0.0) {
        const double k = 0.5 / det;
        const V3 newton = {{k * (-u * v * r[0] - q * w * r[1] + q * u * r[2]),
                            k * (-s * w * r[0] + p * w * r[1] - p * u * r[2]),
                            k * (s * v * r[0] - p * v * r[1] - q * s * r[2])}};
        if (try_step(newton, l, &r, &merit)) continue;
      }
      if (within(*l, r, kDampedBelow) || !damped_step(l, &r, &merit)) break;
    }
    return r;
  }
};

// At most four solutions (two planes, two rays each), without a heap allocation.
struct Solutions {
  std::array<V3, 4> lambda;
  int count = 0;

  const V3* begin() const { return lambda.data(); }
  const V3* end() const { return lambda.data() + count; }
};

// Adds the positive solutions on the plane spanned by u, v (independent), where the
// homogeneous conic `conic` (one of the pencil's two generators) vanishes on the solution rays;
// form is its restriction to the plane.
void solve_on_plane(const DistanceEquations& eq, const Sym3& conic, const BinaryForm& form,
                    const V3& u, const V3& v, Solutions* found) {
  if (form.is_zero()) return;  // the plane lies in both conics: a continuum, not solutions
  if (!form.has_real_roots(u, v, conic)) return;
  std::array<std::array<double, 2>, 2> rays;
  const int ray_count = form.null_rays(&rays);
  for (int i = 0; i < ray_count; ++i) {
    V3 d = rays[i][0] * u + rays[i][1] * v;
    // Only a ray in (or, to rounding, on the border of) an octant of constant sign can be scaled
    // to a positive solution.
    if (d[0] + d[1] + d[2] < 0.0) d = -1.0 * d;
    if (!(min_coeff(d) > -kOctantSlack * max_coeff(d))) continue;
    // The scale from the best-conditioned distance equation: |λ_i f_i - λ_j f_j|² = d_ij².
    const std::array<double, 3> g = {d[0] * d[0] + d[1] * d[1] - 2.0 * eq.c[0] * d[0] * d[1],
                                     d[0] * d[0] + d[2] * d[2] - 2.0 * eq.c[1] * d[0] * d[2],
                                     d[1] * d[1] + d[2] * d[2] - 2.0 * eq.c[2] * d[1] * d[2]};
    const int k = static_cast<int>(std::max_element(g.begin(), g.end()) - g.begin());
    if (!(g[k] > 0.0)) continue;
    V3 l = std::sqrt(eq.a[k] / g[k]) * d;
    const V3 r = eq.refine(&l);
    if (!eq.within(l, r, kMaxResidual) || !(min_coeff(l) > 0.0)) continue;
    const bool seen = std::any_of(found->begin(), found->end(), [&](const V3& o) {
      return max_abs_coeff(o - l) <= kSameSolution * max_coeff(l);
    });
    if (seen) continue;
    assert(found->count < 4);
    found->lambda[found->count++] = l;
  }
}

// Lambda Twist on normalised equations: positive λ solving all three.
void solve_distances(const DistanceEquations& eq, Solutions* found) {
  found->count = 0;
  const auto& a = eq.a;
  const auto& c = eq.c;
  // λᵀ M_k λ = a_k with M_k the pair matrices; eliminating a_2 = 1 (the longest side) gives the
  // two homogeneous conics D1 = M_0 - a_0 M_2 and D2 = M_1 - a_1 M_2.
  const Sym3 d1 = {1.0, -c[0], 0.0, 1.0 - a[0], a[0] * c[2], -a[0]};
  const Sym3 d2 = {1.0, 0.0, -c[1], -a[1], a[1] * c[2], 1.0 - a[1]};
  // det(μ D1 + ν D2) = c0 μ³ + c1 μ² ν + c2 μ ν² + c3 ν³, expanded, with s_k = 1 - c_k².
  const double s0 = 1.0 - c[0] * c[0], s1 = 1.0 - c[1] * c[1], s2 = 1.0 - c[2] * c[2];
  const double triple = c[0] * c[1] * c[2] - 1.0;
  const double c0 = a[0] * (a[0] * s2 - s0);
  const double c1 = a[0] * a[0] * s2 + 2.0 * a[0] * (a[1] * s2 + triple) + (1.0 - a[1]) * s0;
  const double c2 = a[1] * a[1] * s2 + 2.0 * a[1] * (a[0] * s2 + triple) + (1.0 - a[0]) * s1;
  const double c3 = a[1] * (a[1] * s2 - s1);
  // Pencil members (μ, ν) with det = 0, scaled so that max(|μ|, |ν|) = 1. A generator that is
  // itself degenerate (c0 or c3 zero to rounding: symmetric scenes) is a root at γ = 0 or ∞,
  // which the monic cubic blurs: it is added as such.
  std::array<std::array<double, 2>, 5> members;
  int member_count = 0;
  const double c_max = std::max({std::abs(c0), std::abs(c1), std::abs(c2), std::abs(c3)});
  const bool d1_singular = !(std::abs(c0) > kSingularGenerator * c_max);
  const bool d2_singular = !(std::abs(c3) > kSingularGenerator * c_max);
  if (d1_singular && d2_singular) {
    // μ ν (c1 μ + c2 ν) = 0, or the whole pencil is singular.
    const double m = std::max(std::abs(c1), std::abs(c2));
    if (m > 0.0) members[member_count++] = {c2 / m, -c1 / m};
  } else {
    std::array<double, 3> roots;
    const bool in_gamma = std::abs(c3) >= std::abs(c0);
    const double k = 1.0 / (in_gamma ? c3 : c0);
    const int root_count = in_gamma ? real_cubic_roots(k * c2, k * c1, k * c0, &roots)
                                    : real_cubic_roots(k * c1, k * c2, k * c3, &roots);
    for (int i = 0; i < root_count; ++i) {
      const double g = roots[i];  // D1 + γ D2, or γ D1 + D2
      const double small = std::abs(g) <= 1.0 ? g : 1.0 / g;
      const bool first_is_one = in_gamma == (std::abs(g) <= 1.0);
      members[member_count++] =
          first_is_one ? std::array<double, 2>{1.0, small} : std::array<double, 2>{small, 1.0};
    }
  }
  if (d1_singular) members[member_count++] = {1.0, 0.0};
  if (d2_singular) members[member_count++] = {0.0, 1.0};
  // Any degenerate member gives a line pair through the solutions; the best conditioned is one
  // with eigenvalues of opposite signs and equal size: -σ1σ2/(σ1² + σ2²) near 1/2. A single
  // Newton-polished root needs no choice.
  int best = member_count == 1 ? 0 : -1;
  Sym3 d0 = combine(members[0][0], d1, members[0][1], d2);
  double best_score = -1.0;
  bool best_singular = false;
  for (int i = 0; i < member_count && member_count > 1; ++i) {
    const Sym3 m = combine(members[i][0], d1, members[i][1], d2);
    const Sym3 cof = cofactors(m);
    const double norm2 = inner(m, m);
    if (!(norm2 > 0.0)) continue;
    const bool singular =
        std::abs(inner(cof, m)) / 3.0 <= kSingularMember * norm2 * std::sqrt(norm2);
    const double score = -(cof.xx + cof.yy + cof.zz) / norm2;
    if ((singular && !best_singular) || (singular == best_singular && score > best_score)) {
      best = i;
      d0 = m;
      best_score = score;
      best_singular = singular;
    }
  }
  if (best < 0) return;

  // Eigen-decomposition D0 = σ1 e1 e1ᵀ + σ2 e2 e2ᵀ + 0 e0 e0ᵀ: e0 from the rows. The line pair
  // sqrt|σ1| e1·λ = ±sqrt|σ2| e2·λ (real for σ1 σ2 <= 0) is the zero set of D0 restricted to
  // e0⊥ = span(p, q), taken from that 2x2 form directly: neither e1, e2 nor σ's are needed.
  const V3 e0 = null_vector(d0);
  if (!(squared_norm(e0) > 0.5)) return;  // rank <= 1 exactly: the pencil is degenerate
  const V3 p = orthogonal(e0);
  const V3 q = cross(e0, p);
  const V3 d0p = times(d0, p);
  const BinaryForm restricted = {dot(p, d0p), dot(q, d0p), dot(q, times(d0, q))};  // -σ1 σ2
  if (restricted.is_zero()) return;
  if (!restricted.has_real_roots(p, q, d0)) return;
  std::array<std::array<double, 2>, 2> lines;
  const int line_count = restricted.null_rays(&lines);
  // On D0's planes D1 and D2 are proportional (μ D1 = -ν D2): use the larger restriction,
  // expressed once in the basis (e0, p, q) of both planes.
  const Sym3& conic = std::abs(members[best][0]) >= std::abs(members[best][1]) ? d2 : d1;
  const V3 ce0 = times(conic, e0);
  const V3 cp = times(conic, p);
  const double g00 = dot(e0, ce0), g01 = dot(p, ce0), g02 = dot(q, ce0);
  const double g11 = dot(p, cp), g12 = dot(q, cp), g22 = dot(q, times(conic, q));
  for (int i = 0; i < line_count; ++i) {
    const double al = lines[i][0], be = lines[i][1];
    const BinaryForm form = {g00, al * g01 + be * g02,
                             al * al * g11 + 2.0 * al * be * g12 + be * be * g22};
    solve_on_plane(eq, conic, form, e0, al * p + be * q, found);
  }
}

// Orthonormal frame (columns) of a triangle: first axis along p2 - p1, third along its normal.
std::array<V3, 3> triangle_frame(const V3& p0, const V3& p1, const V3& p2) {
  const V3 side = p2 - p1;
  const V3 normal = cross(side, p0 - p1);
  // |normal × side| = |normal| |side|: one division for the three lengths.
  const double side_norm = std::sqrt(squared_norm(side));
  const double normal_norm = std::sqrt(squared_norm(normal));
  const double inverse = 1.0 / (side_norm * normal_norm);
  return {(normal_norm * inverse) * side, inverse * cross(normal, side),
          (side_norm * inverse) * normal};
}

// World-side quantities, shared by all associations. Indices are rotated so that the longest
// side is (order[1], order[2]): it is the equation eliminated into the two conics.
struct World {
  bool valid = false;
  std::array<int, 3> order{};
  std::array<double, 3> a{};  // pairs (0,1), (0,2), (1,2) of the rotated order, max = 1
  double scale = 0.0;         // the longest side
  std::array<V3, 3> frame{};  // orthonormal, first axis along the longest side
  V3 centroid{};
};

World prepare_world(const std::array<Vector3d, 3>& points) {
  World w;
  std::array<V3, 3> x;
  for (int i = 0; i < 3; ++i) {
    if (!points[i].allFinite()) return w;
    x[i] = from_eigen(points[i]);
  }
  const std::array<double, 3> side2 = {squared_norm(x[1] - x[2]), squared_norm(x[0] - x[2]),
                                       squared_norm(x[0] - x[1])};  // opposite vertex k
  const int o = static_cast<int>(std::max_element(side2.begin(), side2.end()) - side2.begin());
  w.order = {o, (o + 1) % 3, (o + 2) % 3};
  const double longest2 = side2[o];
  if (!(longest2 > 0.0) || !std::isfinite(longest2)) return w;
  const V3& p0 = x[w.order[0]];
  const V3& p1 = x[w.order[1]];
  const V3& p2 = x[w.order[2]];
  const double twice_area = std::sqrt(squared_norm(cross(p1 - p0, p2 - p0)));
  if (!(twice_area > kMinRelativeHeight * longest2)) return w;
  w.a = {side2[w.order[2]] / longest2, side2[w.order[1]] / longest2, 1.0};
  w.scale = std::sqrt(longest2);
  w.frame = triangle_frame(p0, p1, p2);
  w.centroid = (1.0 / 3.0) * (p0 + p1 + p2);
  w.valid = true;
  return w;
}

// Bearing-side quantities, shared by all associations.
struct Sight {
  bool valid = false;
  std::array<V3, 3> unit{};
  std::array<double, 3> inverse_norm{};
  std::array<std::array<double, 3>, 3> cosine{};
};

Sight prepare_sight(const std::array<Vector3d, 3>& f) {
  Sight s;
  for (int i = 0; i < 3; ++i) {
    // Scaled first, so that |f|² neither overflows nor underflows.
    const V3 fi = from_eigen(f[i]);
    const double largest = max_abs_coeff(fi);
    if (!(largest > 0.0) || !std::isfinite(largest)) return s;
    const V3 g = (1.0 / largest) * fi;
    const double n = std::sqrt(squared_norm(g));
    s.unit[i] = (1.0 / n) * g;
    s.inverse_norm[i] = 1.0 / (largest * n);
    if (!(s.inverse_norm[i] > 0.0) || !std::isfinite(s.inverse_norm[i])) return s;
  }
  for (int i = 0; i < 3; ++i) {
    s.cosine[i][i] = 1.0;
    for (int j = i + 1; j < 3; ++j) {
      const double cij = dot(s.unit[i], s.unit[j]);
      const double sine2 = squared_norm(cross(s.unit[i], s.unit[j]));
      if (cij > 0.0 && sine2 < kMinBearingSine * kMinBearingSine) return s;
      s.cosine[i][j] = s.cosine[j][i] = std::clamp(cij, -1.0, 1.0);
    }
  }
  s.valid = true;
  return s;
}

// Distances of world points 0..2, seen along bearings m[0..2].
Solutions distances(const World& w, const Sight& s, const std::array<int, 3>& m) {
  const std::array<int, 3>& o = w.order;
  const DistanceEquations eq{
      w.a, {s.cosine[m[o[0]]][m[o[1]]], s.cosine[m[o[0]]][m[o[2]]], s.cosine[m[o[1]]][m[o[2]]]}};
  Solutions rotated, out;
  solve_distances(eq, &rotated);
  for (const V3& r : rotated) {
    V3 l;
    for (int i = 0; i < 3; ++i) l[o[i]] = w.scale * r[i];
    if (std::isfinite(l[0] + l[1] + l[2])) out.lambda[out.count++] = l;
  }
  return out;
}

bool pose_from_distances(const World& w, const Sight& s, const std::array<int, 3>& m,
                         const V3& dist, P3PPose* pose) {
  const std::array<int, 3>& o = w.order;
  std::array<V3, 3> y;
  for (int i = 0; i < 3; ++i) y[i] = dist[o[i]] * s.unit[m[o[i]]];
  const std::array<V3, 3> f = triangle_frame(y[0], y[1], y[2]);
  // R = F_sensor F_worldᵀ and t = centroid_sensor - R centroid_world.
  const V3 centroid = (1.0 / 3.0) * (y[0] + y[1] + y[2]);
  double sum = 0.0;  // a NaN or an infinity anywhere makes it non-finite
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int row = 0; row < 3; ++row) {
    double moved = 0.0;
    for (int col = 0; col < 3; ++col) {
      const double e =
          f[0][row] * w.frame[0][col] + f[1][row] * w.frame[1][col] + f[2][row] * w.frame[2][col];
      R(row, col) = e;
      moved += e * w.centroid[col];
      sum += e;
    }
    t[row] = centroid[row] - moved;
    pose->lambda[row] = dist[row] * s.inverse_norm[m[row]];
    sum += t[row] + pose->lambda[row];
  }
  pose->sensor_T_world = Pose(R, t);
  return std::isfinite(sum);
}

constexpr std::array<int, 3> kIdentity = {0, 1, 2};

}  // namespace

int p3p_distances(const std::array<Vector3d, 3>& bearings,
                  const std::array<Vector3d, 3>& world_points, std::vector<Vector3d>* lambdas) {
  assert(lambdas != nullptr);
  lambdas->clear();
  const World w = prepare_world(world_points);
  const Sight s = prepare_sight(bearings);
  if (!w.valid || !s.valid) return 0;
  for (const V3& d : distances(w, s, kIdentity)) {
    lambdas->emplace_back(d[0] * s.inverse_norm[0], d[1] * s.inverse_norm[1],
                          d[2] * s.inverse_norm[2]);
  }
  return static_cast<int>(lambdas->size());
}

int p3p(const std::array<Vector3d, 3>& bearings, const std::array<Vector3d, 3>& world_points,
        std::vector<P3PPose>* out) {
  assert(out != nullptr);
  out->clear();
  const World w = prepare_world(world_points);
  const Sight s = prepare_sight(bearings);
  if (!w.valid || !s.valid) return 0;
  for (const V3& d : distances(w, s, kIdentity)) {
    P3PPose pose;
    if (pose_from_distances(w, s, kIdentity, d, &pose)) out->push_back(pose);
  }
  return static_cast<int>(out->size());
}

int p3p_all_associations(const std::array<Vector3d, 3>& bearings,
                         const std::array<Vector3d, 3>& world_points,
                         std::vector<P3PAssociatedPose>* out) {
  assert(out != nullptr);
  out->clear();
  const World w = prepare_world(world_points);
  const Sight s = prepare_sight(bearings);
  if (!w.valid || !s.valid) return 0;
  constexpr std::array<std::array<int, 3>, 6> kAssociations = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const std::array<int, 3>& m : kAssociations) {
    for (const V3& d : distances(w, s, m)) {
      P3PAssociatedPose p;  // every field is written below
      p.association = m;
      if (pose_from_distances(w, s, m, d, &p.pose)) out->push_back(p);
    }
  }
  return static_cast<int>(out->size());
}

}  // namespace setloc
