// Plane, sphere, torus, cylinder and cone: closed-form closest points (docs/model.md
// section 7). The ellipsoid is in ellipsoid.cpp, saddle and catenoid (iterative
// closest points) in minimal_surfaces.cpp.
#include "surfaces/analytic_surfaces.h"

#include <cmath>
#include <numbers>

#include "core/error.h"
#include "surfaces/surface_detail.h"

namespace gg {

using detail::format_number;
using detail::require_positive;
using detail::tangent_part;
using std::numbers::pi;

Vec3 Surface::parametric_normal(double u, double v) const {
  return normalized(cross(point_du(u, v), point_dv(u, v)));
}

// --- plane ---------------------------------------------------------------------------

Plane::Plane(double size) : size_(size) { require_positive("plane", "size", size); }
std::string Plane::spec() const { return "plane:size=" + format_number(size_); }
Vec3 Plane::closest_point(const Vec3& p) const { return {p.x, p.y, 0}; }
Vec3 Plane::normal(const Vec3&) const { return {0, 0, 1}; }
double Plane::gaussian_curvature(const Vec3&) const { return 0; }
Vec3 Plane::shape_operator(const Vec3&, const Vec3&) const { return {}; }
double Plane::distance(const Vec3& p) const { return p.z; }
ParameterDomain Plane::domain() const { return {-size_, size_, -size_, size_, false, false}; }
Vec3 Plane::point(double u, double v) const { return {u, v, 0}; }
Vec3 Plane::point_du(double, double) const { return {1, 0, 0}; }
Vec3 Plane::point_dv(double, double) const { return {0, 1, 0}; }

// --- sphere --------------------------------------------------------------------------

Sphere::Sphere(double radius) : radius_(radius) { require_positive("sphere", "R", radius); }
std::string Sphere::spec() const { return "sphere:R=" + format_number(radius_); }
Vec3 Sphere::closest_point(const Vec3& p) const {
  const double n = norm(p);
  if (n == 0) return {0, 0, radius_};  // the centre: every point is closest
  return p * (radius_ / n);
}
Vec3 Sphere::normal(const Vec3& on_surface) const {
  const Vec3 n = normalized(on_surface);
  return norm2(n) > 0 ? n : Vec3{0, 0, 1};
}
double Sphere::gaussian_curvature(const Vec3&) const { return 1 / (radius_ * radius_); }
// n = p / R: D_w n = P w / R.
Vec3 Sphere::shape_operator(const Vec3& q, const Vec3& w) const {
  return tangent_part(normal(q), w) / radius_;
}
double Sphere::distance(const Vec3& p) const { return norm(p) - radius_; }
ParameterDomain Sphere::domain() const { return {0, 2 * pi, -pi / 2, pi / 2, true, false}; }
Vec3 Sphere::point(double u, double v) const {
  return radius_ * Vec3{std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
}
Vec3 Sphere::point_du(double u, double v) const {
  return radius_ * Vec3{-std::cos(v) * std::sin(u), std::cos(v) * std::cos(u), 0};
}
Vec3 Sphere::point_dv(double u, double v) const {
  return radius_ * Vec3{-std::sin(v) * std::cos(u), -std::sin(v) * std::sin(u), std::cos(v)};
}

// --- torus ---------------------------------------------------------------------------

Torus::Torus(double a, double b) : a_(a), b_(b) {
  require_positive("torus", "a", a);
  require_positive("torus", "b", b);
  if (!(b < a))
    throw UsageError("torus: tube radius b=" + format_number(b) + " must be smaller than a=" +
                     format_number(a) + " (a horn or spindle torus is not a smooth surface)");
}
std::string Torus::spec() const {
  return "torus:a=" + format_number(a_) + ",b=" + format_number(b_);
}
namespace {
// Unit vector from the axis towards p in the xy-plane; +x for a point on the axis.
Vec3 radial_direction(const Vec3& p) {
  const double rho = std::hypot(p.x, p.y);
  return rho > 0 ? Vec3{p.x / rho, p.y / rho, 0} : Vec3{1, 0, 0};
}
}  // namespace
Vec3 Torus::closest_point(const Vec3& p) const {
  const Vec3 centre = a_ * radial_direction(p);  // nearest point of the centre circle
  const Vec3 q = p - centre;
  const double n = norm(q);
  if (n == 0) return centre + b_ * radial_direction(p);
  return centre + q * (b_ / n);
}
Vec3 Torus::normal(const Vec3& on_surface) const {
  const Vec3 q = on_surface - a_ * radial_direction(on_surface);
  const double n = norm(q);
  return n > 0 ? q / n : radial_direction(on_surface);
}
double Torus::gaussian_curvature(const Vec3& on_surface) const {
  // cos v = (rho - a) / b, a + b cos v = rho: K = cos v / (b (a + b cos v)).
  const double rho = std::hypot(on_surface.x, on_surface.y);
  return (rho - a_) / (b_ * b_ * rho);
}
// n = (cos v cos u, cos v sin u, sin v): dn/du = (cos v / rho) point_du,
// dn/dv = point_dv / b, so S = (cos v / rho) e_u e_u^T + (1 / b) e_v e_v^T with
// cos v / rho = (rho - a) / (b rho).
Vec3 Torus::shape_operator(const Vec3& q, const Vec3& w) const {
  const double rho = std::hypot(q.x, q.y);
  const Vec3 r = radial_direction(q);
  const Vec3 e_u{-r.y, r.x, 0};
  const Vec3 n = normal(q);
  const Vec3 e_v = cross(n, e_u);
  const double k_u = rho > 0 ? (rho - a_) / (b_ * rho) : 0;
  return (k_u * dot(w, e_u)) * e_u + (dot(w, e_v) / b_) * e_v;
}
double Torus::distance(const Vec3& p) const {
  return norm(p - a_ * radial_direction(p)) - b_;
}
ParameterDomain Torus::domain() const { return {0, 2 * pi, 0, 2 * pi, true, true}; }
Vec3 Torus::point(double u, double v) const {
  const double rho = a_ + b_ * std::cos(v);
  return {rho * std::cos(u), rho * std::sin(u), b_ * std::sin(v)};
}
Vec3 Torus::point_du(double u, double v) const {
  const double rho = a_ + b_ * std::cos(v);
  return {-rho * std::sin(u), rho * std::cos(u), 0};
}
Vec3 Torus::point_dv(double u, double v) const {
  return {-b_ * std::sin(v) * std::cos(u), -b_ * std::sin(v) * std::sin(u), b_ * std::cos(v)};
}

// --- cylinder ------------------------------------------------------------------------

Cylinder::Cylinder(double r, double h) : r_(r), h_(h) {
  require_positive("cylinder", "r", r);
  require_positive("cylinder", "h", h);
}
std::string Cylinder::spec() const {
  return "cylinder:r=" + format_number(r_) + ",h=" + format_number(h_);
}
Vec3 Cylinder::closest_point(const Vec3& p) const {
  const Vec3 d = radial_direction(p);
  return {r_ * d.x, r_ * d.y, p.z};
}
Vec3 Cylinder::normal(const Vec3& on_surface) const { return radial_direction(on_surface); }
double Cylinder::gaussian_curvature(const Vec3&) const { return 0; }
// n = (cos u, sin u, 0): dn/du = point_du / r, dn/dz = 0.
Vec3 Cylinder::shape_operator(const Vec3& q, const Vec3& w) const {
  const Vec3 r = radial_direction(q);
  const Vec3 e_u{-r.y, r.x, 0};
  return (dot(w, e_u) / r_) * e_u;
}
double Cylinder::distance(const Vec3& p) const { return std::hypot(p.x, p.y) - r_; }
double Cylinder::scale() const { return std::max(r_, h_); }
ParameterDomain Cylinder::domain() const { return {0, 2 * pi, -h_ / 2, h_ / 2, true, false}; }
Vec3 Cylinder::point(double u, double v) const { return {r_ * std::cos(u), r_ * std::sin(u), v}; }
Vec3 Cylinder::point_du(double u, double) const {
  return {-r_ * std::sin(u), r_ * std::cos(u), 0};
}
Vec3 Cylinder::point_dv(double, double) const { return {0, 0, 1}; }

// --- cone ----------------------------------------------------------------------------

Cone::Cone(double r, double h) : r_(r), h_(h) {
  require_positive("cone", "r", r);
  require_positive("cone", "h", h);
}
std::string Cone::spec() const { return "cone:r=" + format_number(r_) + ",h=" + format_number(h_); }
double Cone::slant_length() const { return std::hypot(r_, h_); }
double Cone::apex_angle_defect() const { return 2 * pi * (1 - r_ / slant_length()); }
// In the meridian half-plane (rho >= 0, z) the cone is the ray from the apex (0, h)
// along d = (r, -h) / L; the outward meridian normal is (h, r) / L. The mirror ray
// (rho < 0) is never closer to a point with rho >= 0.
Vec3 Cone::closest_point(const Vec3& p) const {
  const double L = slant_length();
  const double rho = std::hypot(p.x, p.y);
  const double t = (rho * r_ - (p.z - h_) * h_) / L;  // (rho, z - h) . d
  if (t <= 0) return apex();
  const Vec3 d = radial_direction(p);
  const double rho_c = t * r_ / L;
  return {rho_c * d.x, rho_c * d.y, h_ - t * h_ / L};
}
Vec3 Cone::normal(const Vec3& on_surface) const {
  const double rho = std::hypot(on_surface.x, on_surface.y);
  if (rho == 0) return {0, 0, 1};
  const double L = slant_length();
  return {h_ * on_surface.x / (rho * L), h_ * on_surface.y / (rho * L), r_ / L};
}
double Cone::gaussian_curvature(const Vec3&) const { return 0; }
// n = (h cos u, h sin u, r) / L: dn/du = (h / (L rho)) point_du, constant along a
// generator. Zero at the apex (no tangent plane).
Vec3 Cone::shape_operator(const Vec3& q, const Vec3& w) const {
  const double rho = std::hypot(q.x, q.y);
  if (rho == 0) return {};
  const Vec3 e_u{-q.y / rho, q.x / rho, 0};
  return (h_ / (slant_length() * rho) * dot(w, e_u)) * e_u;
}
double Cone::distance(const Vec3& p) const {
  const double L = slant_length();
  const double rho = std::hypot(p.x, p.y);
  const double t = (rho * r_ - (p.z - h_) * h_) / L;
  if (t <= 0) return norm(p - apex());  // above the apex: outside, nearest the apex
  return (rho * h_ + (p.z - h_) * r_) / L;
}
double Cone::scale() const { return std::max(r_, h_); }
ParameterDomain Cone::domain() const { return {0, 2 * pi, 0, 1, true, false}; }
Vec3 Cone::point(double u, double v) const {
  const double rho = (1 - v) * r_;
  return {rho * std::cos(u), rho * std::sin(u), v * h_};
}
Vec3 Cone::point_du(double u, double v) const {
  const double rho = (1 - v) * r_;
  return {-rho * std::sin(u), rho * std::cos(u), 0};
}
Vec3 Cone::point_dv(double u, double) const { return {-r_ * std::cos(u), -r_ * std::sin(u), h_}; }

}  // namespace gg
