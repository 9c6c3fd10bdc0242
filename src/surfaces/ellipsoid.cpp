// The ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 (docs/model.md section 7), with its closest
// point by bisection on the Lagrange multiplier.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface_detail.h"

namespace gg {

using detail::format_number;
using detail::require_positive;
using detail::tangent_part;
using std::numbers::pi;

Ellipsoid::Ellipsoid(double a, double b, double c) : a_(a), b_(b), c_(c) {
  require_positive("ellipsoid", "a", a);
  require_positive("ellipsoid", "b", b);
  require_positive("ellipsoid", "c", c);
}
std::string Ellipsoid::spec() const {
  return "ellipsoid:a=" + format_number(a_) + ",b=" + format_number(b_) + ",c=" + format_number(c_);
}
double Ellipsoid::scale() const { return std::max({a_, b_, c_}); }

// Closest point x of the ellipsoid to p: x_i = e_i^2 p_i / (e_i^2 + t) for the Lagrange
// multiplier t >= -e_min^2 that puts x on the surface. In w = t + e_min^2 >= 0, with
// d_i = e_i^2 - e_min^2 >= 0 (computed as (e_i - e_min)(e_i + e_min), exact enough),
// w is the root of
//   F(w) = sum_i (e_i p_i / (d_i + w))^2 - 1,
// which decreases on (0, inf); bisecting in w keeps its relative precision even when
// the root is tiny (p deep inside, near the plane of the larger axes). Working with
// |p_i| keeps x in p's octant. If the components along the smallest axes vanish and
// F(0) <= 0, the root is w = 0 itself and the remaining component is fixed by the
// equation instead (the classical degenerate case).
Vec3 Ellipsoid::closest_point(const Vec3& p) const {
  const std::array<double, 3> e = {a_, b_, c_};
  const std::array<double, 3> y = {std::abs(p.x), std::abs(p.y), std::abs(p.z)};
  const double e_min = std::min({a_, b_, c_});
  std::array<double, 3> d{};
  for (int i = 0; i < 3; ++i) d[i] = (e[i] - e_min) * (e[i] + e_min);
  auto F = [&](double w) {
    double s = -1;
    for (int i = 0; i < 3; ++i)
      if (y[i] > 0) {
        const double q = e[i] * y[i] / (d[i] + w);
        s += q * q;
      }
    return s;
  };
  // A component with y_i > 0 on a smallest axis (d_i = 0) puts a pole at w = 0.
  bool pole = false;
  double w_lo = 0;
  for (int i = 0; i < 3; ++i)
    if (y[i] > 0 && d[i] == 0) {
      pole = true;
      w_lo = std::max(w_lo, e[i] * y[i]);  // that term alone is >= 1 there: F >= 0
    }

  std::array<double, 3> x{};
  if (pole || F(0) > 0) {
    double s = 0;
    for (int i = 0; i < 3; ++i) s += e[i] * e[i] * y[i] * y[i];
    double lo = w_lo, hi = std::sqrt(s);  // every term <= e_i^2 y_i^2 / s at hi: F <= 0
    for (int it = 0; it < 4000 && hi - lo > 2 * std::numeric_limits<double>::epsilon() * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (F(mid) > 0 ? lo : hi) = mid;
    }
    const double w = 0.5 * (lo + hi);
    for (int i = 0; i < 3; ++i) x[i] = e[i] * e[i] * y[i] / (d[i] + w);
  } else {
    double used = 0;  // sum (x_i / e_i)^2 over the axes longer than e_min
    int last_min_axis = 0;
    for (int i = 0; i < 3; ++i) {
      if (d[i] == 0) {
        last_min_axis = i;
        continue;
      }
      x[i] = e[i] * e[i] * y[i] / d[i];
      used += (x[i] / e[i]) * (x[i] / e[i]);
    }
    x[last_min_axis] = e_min * std::sqrt(std::max(0.0, 1 - used));
  }
  return {std::copysign(x[0], p.x), std::copysign(x[1], p.y), std::copysign(x[2], p.z)};
}
Vec3 Ellipsoid::normal(const Vec3& q) const {
  return normalized(Vec3{q.x / (a_ * a_), q.y / (b_ * b_), q.z / (c_ * c_)});
}
double Ellipsoid::gaussian_curvature(const Vec3& q) const {
  // K = 1 / (a^2 b^2 c^2 (x^2/a^4 + y^2/b^4 + z^2/c^4)^2).
  const double s = q.x * q.x / (a_ * a_ * a_ * a_) + q.y * q.y / (b_ * b_ * b_ * b_) +
                   q.z * q.z / (c_ * c_ * c_ * c_);
  const double abc = a_ * b_ * c_;
  return 1 / (abc * abc * s * s);
}
// F = (x^2/a^2 + y^2/b^2 + z^2/c^2) / 2: grad F = p / e^2, Hess F = diag(1 / e^2).
Vec3 Ellipsoid::shape_operator(const Vec3& q, const Vec3& w) const {
  const Vec3 g{q.x / (a_ * a_), q.y / (b_ * b_), q.z / (c_ * c_)};
  const double ng = norm(g);
  const Vec3 n = g / ng;
  const Vec3 t = tangent_part(n, w);
  return tangent_part(n, Vec3{t.x / (a_ * a_), t.y / (b_ * b_), t.z / (c_ * c_)}) / ng;
}
// F(p) = |p / e| - 1 (the implicit equation scaled so F is dimensionless with gradient
// (p / e^2) / |p / e|): F / |grad F| is the distance to first order.
double Ellipsoid::distance(const Vec3& p) const {
  const Vec3 q{p.x / a_, p.y / b_, p.z / c_};
  const Vec3 g{q.x / a_, q.y / b_, q.z / c_};
  const double nq = norm(q), ng = norm(g);
  if (ng == 0) return -std::min({a_, b_, c_});  // the centre
  return (nq - 1) * nq / ng;
}
ParameterDomain Ellipsoid::domain() const { return {0, 2 * pi, -pi / 2, pi / 2, true, false}; }
Vec3 Ellipsoid::point(double u, double v) const {
  return {a_ * std::cos(v) * std::cos(u), b_ * std::cos(v) * std::sin(u), c_ * std::sin(v)};
}
Vec3 Ellipsoid::point_du(double u, double v) const {
  return {-a_ * std::cos(v) * std::sin(u), b_ * std::cos(v) * std::cos(u), 0};
}
Vec3 Ellipsoid::point_dv(double u, double v) const {
  return {-a_ * std::sin(v) * std::cos(u), -b_ * std::sin(v) * std::sin(u), c_ * std::cos(v)};
}

}  // namespace gg
