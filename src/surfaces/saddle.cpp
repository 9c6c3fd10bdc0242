// The saddle z = c x y (a hyperbolic paraboloid, docs/model.md section 7) over
// [-size, size]^2, with its closest point by safeguarded Newton iteration.
#include <algorithm>
#include <cmath>

#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface_detail.h"

namespace gg {

using detail::format_number;
using detail::require_positive;
using detail::tangent_part;

Saddle::Saddle(double c, double size) : c_(c), size_(size) {
  require_positive("saddle", "c", c);
  require_positive("saddle", "size", size);
}
std::string Saddle::spec() const {
  return "saddle:c=" + format_number(c_) + ",size=" + format_number(size_);
}
double Saddle::scale() const { return size_ * std::max(1.0, c_ * size_); }

// Minimise f(u, v) = |(u, v, c u v) - p|^2 / 2 over the whole graph. Newton steps on
// grad f with a backtracking line search on f; where the Hessian is not positive
// definite (far from the surface) a gradient step instead. Starts from the first-order
// foot p - distance(p) n(p). Converges quadratically near the surface: ~1e-15 relative.
Vec3 Saddle::closest_point(const Vec3& p) const {
  const double c = c_;
  auto f = [&](double u, double v) {
    const double dz = c * u * v - p.z;
    return 0.5 * ((u - p.x) * (u - p.x) + (v - p.y) * (v - p.y) + dz * dz);
  };
  double u = p.x, v = p.y;
  {
    const double w = std::sqrt(1 + c * c * (u * u + v * v));
    const double d = (p.z - c * u * v) / w;  // first-order signed distance
    const double u1 = u + d * c * v / w, v1 = v + d * c * u / w;
    if (std::isfinite(u1) && std::isfinite(v1) && f(u1, v1) <= f(u, v)) u = u1, v = v1;
  }
  const double length = std::max({1.0, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  auto gradient = [&](double uu, double vv, double& gu, double& gv) {
    const double dz = c * uu * vv - p.z;
    gu = (uu - p.x) + dz * c * vv;
    gv = (vv - p.y) + dz * c * uu;
  };
  for (int it = 0; it < 200; ++it) {
    double gu, gv;
    gradient(u, v, gu, gv);
    const double huu = 1 + c * c * v * v, hvv = 1 + c * c * u * u;
    const double huv = c * (2 * c * u * v - p.z);
    const double det = huu * hvv - huv * huv;
    double su, sv;
    if (det > 0) {
      su = -(hvv * gu - huv * gv) / det;
      sv = -(huu * gv - huv * gu) / det;
    } else {
      // Indefinite: descend along -grad plus the direction of negative curvature (the
      // eigenvector of the smallest eigenvalue), which also escapes a stationary point
      // of f such as the origin seen from a point on the z-axis.
      const double mean = 0.5 * (huu + hvv), rad = std::hypot(0.5 * (huu - hvv), huv);
      const double lambda = mean - rad;  // < 0 here
      double eu = huv, ev = lambda - huu;
      if (std::abs(eu) + std::abs(ev) == 0) eu = lambda - hvv, ev = huv;
      const double en = std::hypot(eu, ev);
      eu /= en, ev /= en;
      if (eu * gu + ev * gv > 0) eu = -eu, ev = -ev;
      su = -gu / std::max(huu, hvv) + length * eu;
      sv = -gv / std::max(huu, hvv) + length * ev;
    }
    // Accept the full step if it lowers f or |grad f| (near the minimum f cannot resolve
    // the progress, the gradient can); else backtrack on f.
    double step = 1;
    double g1u, g1v;
    gradient(u + su, v + sv, g1u, g1v);
    const double f0 = f(u, v);
    if (!(f(u + su, v + sv) <= f0 || g1u * g1u + g1v * g1v < gu * gu + gv * gv)) {
      while (step > 1e-12 && !(f(u + step * su, v + step * sv) < f0)) step *= 0.5;
      if (step <= 1e-12) break;  // no descent left: at the minimum to rounding
    }
    u += step * su;
    v += step * sv;
    if (std::abs(step * su) + std::abs(step * sv) <= 1e-15 * length) break;
  }
  return {u, v, c * u * v};
}
Vec3 Saddle::normal(const Vec3& q) const { return normalized(Vec3{-c_ * q.y, -c_ * q.x, 1}); }
double Saddle::gaussian_curvature(const Vec3& q) const {
  const double w2 = 1 + c_ * c_ * (q.x * q.x + q.y * q.y);
  return -c_ * c_ / (w2 * w2);
}
// F = z - c x y: Hess F w = -c (w_y, w_x, 0).
Vec3 Saddle::shape_operator(const Vec3& q, const Vec3& w) const {
  const Vec3 g{-c_ * q.y, -c_ * q.x, 1};
  const double ng = norm(g);
  const Vec3 n = g / ng;
  const Vec3 t = tangent_part(n, w);
  return tangent_part(n, Vec3{-c_ * t.y, -c_ * t.x, 0}) / ng;
}
// F = z - c x y, |grad F| = sqrt(1 + c^2 (x^2 + y^2)).
double Saddle::distance(const Vec3& p) const {
  return (p.z - c_ * p.x * p.y) / std::sqrt(1 + c_ * c_ * (p.x * p.x + p.y * p.y));
}
ParameterDomain Saddle::domain() const { return {-size_, size_, -size_, size_, false, false}; }
Vec3 Saddle::point(double u, double v) const { return {u, v, c_ * u * v}; }
Vec3 Saddle::point_du(double, double v) const { return {1, 0, c_ * v}; }
Vec3 Saddle::point_dv(double u, double) const { return {0, 1, c_ * u}; }

}  // namespace gg
