// The catenoid x^2 + y^2 = c^2 cosh^2(z / c) (docs/model.md section 7), patch |z| <= h/2,
// with its closest point by Newton iteration in the meridian plane.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <numbers>

#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface_detail.h"

namespace gg {

using detail::format_number;
using detail::require_positive;
using detail::tangent_part;
using std::numbers::pi;

Catenoid::Catenoid(double c, double h) : c_(c), h_(h) {
  require_positive("catenoid", "c", c);
  require_positive("catenoid", "h", h);
  if (!std::isfinite(c * std::cosh(h / (2 * c))))
    throw UsageError("catenoid: h=" + format_number(h) + " is too large for c=" + format_number(c) +
                     " (the rim radius c cosh(h / 2c) overflows)");
}
std::string Catenoid::spec() const {
  return "catenoid:c=" + format_number(c_) + ",h=" + format_number(h_);
}
double Catenoid::scale() const { return std::max(c_ * std::cosh(h_ / (2 * c_)), h_); }

// In the meridian half-plane the catenoid is the curve (c cosh(t/c), t). The foot of
// (rho0, z0) minimises f(t) = ((rho0 - c cosh(t/c))^2 + (z0 - t)^2) / 2, a root of
//   g(t) = -(rho0 - c cosh(t/c)) sinh(t/c) - (z0 - t),
//   g'(t) = sinh^2(t/c) - (rho0 - c cosh(t/c)) cosh(t/c) / c + 1.
// Newton from the first-order foot converges quadratically for points closer than the
// radius of curvature c cosh^2(t/c); otherwise (or if Newton misbehaves) the global
// minimum is located by sampling f on [z0 - D, z0 + D] (D = distance to the curve point
// at height z0 bounds |t - z0|) and then polished by Newton.
Vec3 Catenoid::closest_point(const Vec3& p) const {
  const double c = c_;
  const double rho0 = std::hypot(p.x, p.y), z0 = p.z;
  auto f = [&](double t) {
    const double dr = rho0 - c * std::cosh(t / c), dz = z0 - t;
    return 0.5 * (dr * dr + dz * dz);
  };
  auto newton = [&](double t, double lo, double hi, int iterations) {
    for (int it = 0; it < iterations; ++it) {
      const double ch = std::cosh(t / c), sh = std::sinh(t / c);
      const double dr = rho0 - c * ch;
      const double g = -dr * sh - (z0 - t);
      const double gp = sh * sh - dr * ch / c + 1;
      if (!(gp > 0) || !std::isfinite(g)) return std::pair{t, false};
      const double t1 = std::clamp(t - g / gp, lo, hi);
      const double step = t1 - t;
      t = t1;
      if (std::abs(step) <= 1e-15 * std::max({1.0, std::abs(t), c})) return std::pair{t, true};
    }
    return std::pair{t, false};
  };
  // cosh overflows beyond 710: the foot of any finite point has |t| far below 700 c
  // (the radius grows like e^{|t|/c}), so the search never needs to look further.
  const double t_max = 700 * c;
  const double D = std::sqrt(2 * f(z0));
  double lo = -t_max, hi = t_max;
  if (std::isfinite(D)) lo = std::max(lo, z0 - D), hi = std::min(hi, z0 + D);
  double t = std::numeric_limits<double>::quiet_NaN();
  bool ok = false;
  if (std::isfinite(D)) {
    // First-order foot: move along the normal (1, -sinh) / cosh by the implicit distance.
    const double ch0 = std::cosh(z0 / c), sh0 = std::sinh(z0 / c);
    const double d0 = (rho0 - c * ch0) / ch0;
    const double start = z0 + d0 * sh0 / ch0;
    if (std::isfinite(start)) std::tie(t, ok) = newton(std::clamp(start, lo, hi), lo, hi, 30);
  }
  if (!ok || !(f(t) <= f(z0)) || std::abs(rho0 - c * std::cosh(t / c)) > c * std::cosh(t / c)) {
    // Zoom in on the global minimum: sample, narrow to the best sample's neighbours.
    constexpr int kSamples = 64;
    double best = std::clamp(z0, lo, hi), fbest = f(best);
    double a = lo, b = hi;
    for (int round = 0; round < 12; ++round) {
      for (int i = 0; i <= kSamples; ++i) {
        const double ti = a + (b - a) * i / kSamples;
        if (const double fi = f(ti); fi < fbest) best = ti, fbest = fi;
      }
      const double w = 2 * (b - a) / kSamples;
      a = std::max(lo, best - w), b = std::min(hi, best + w);
    }
    const double t2 = newton(best, a, b, 60).first;
    t = (f(t2) <= fbest) ? t2 : best;
  }
  const double rho = c * std::cosh(t / c);
  const double ux = rho0 > 0 ? p.x / rho0 : 1, uy = rho0 > 0 ? p.y / rho0 : 0;
  return {rho * ux, rho * uy, t};
}
Vec3 Catenoid::normal(const Vec3& q) const {
  const double rho = std::hypot(q.x, q.y);
  const double ux = rho > 0 ? q.x / rho : 1, uy = rho > 0 ? q.y / rho : 0;
  const double ch = std::cosh(q.z / c_), sh = std::sinh(q.z / c_);
  return {ux / ch, uy / ch, -sh / ch};
}
double Catenoid::gaussian_curvature(const Vec3& q) const {
  const double ch = std::cosh(q.z / c_);
  return -1 / (c_ * c_ * ch * ch * ch * ch);
}
// F = rho - c cosh(z / c): Hess F = (I_xy - rhat rhat^T) / rho - (cosh(z/c) / c) e_z e_z^T,
// |grad F| = cosh(z / c).
Vec3 Catenoid::shape_operator(const Vec3& q, const Vec3& w) const {
  const Vec3 n = normal(q);
  const Vec3 t = tangent_part(n, w);
  const double rho = std::hypot(q.x, q.y);
  const double ux = rho > 0 ? q.x / rho : 1, uy = rho > 0 ? q.y / rho : 0;
  const double ch = std::cosh(q.z / c_);
  const double along = t.x * ux + t.y * uy;
  const Vec3 h{(t.x - along * ux) / rho, (t.y - along * uy) / rho, -ch / c_ * t.z};
  return tangent_part(n, h) / ch;
}
// F = rho - c cosh(z / c), |grad F| = cosh(z / c).
double Catenoid::distance(const Vec3& p) const {
  const double ch = std::cosh(p.z / c_);
  return (std::hypot(p.x, p.y) - c_ * ch) / ch;
}
ParameterDomain Catenoid::domain() const { return {0, 2 * pi, -h_ / 2, h_ / 2, true, false}; }
Vec3 Catenoid::point(double u, double v) const {
  const double rho = c_ * std::cosh(v / c_);
  return {rho * std::cos(u), rho * std::sin(u), v};
}
Vec3 Catenoid::point_du(double u, double v) const {
  const double rho = c_ * std::cosh(v / c_);
  return {-rho * std::sin(u), rho * std::cos(u), 0};
}
Vec3 Catenoid::point_dv(double u, double v) const {
  const double sh = std::sinh(v / c_);
  return {sh * std::cos(u), sh * std::sin(u), 1};
}

}  // namespace gg
