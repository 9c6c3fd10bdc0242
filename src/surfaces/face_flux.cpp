// The exact flux of an analytic surface's K through a mesh face: see face_flux.h.
#include "surfaces/face_flux.h"

#include <cmath>

#include "core/error.h"
#include "geometry/triangle_quadrature.h"

namespace gg {

namespace {

// K(X) times the area element of the projection at x = p0 + b1 e1 + b2 e2.
double projected_curvature_density(const Surface& surface, const Vec3& x, const Vec3& e1xe2) {
  const Vec3 X = surface.closest_point(x);
  const Vec3 n = surface.normal(X);
  const double d = dot(x - X, n);
  Vec3 t1 = std::abs(n.x) < 0.8 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  t1 = normalized(t1 - dot(t1, n) * n);
  const Vec3 t2 = cross(n, t1);
  const double trace = surface.second_fundamental_form(X, t1) + surface.second_fundamental_form(X, t2);
  const double K = surface.gaussian_curvature(X);
  return K * std::abs(dot(e1xe2, n)) / (1 + d * trace + d * d * K);
}

}  // namespace

double exact_face_flux(const Surface& surface, const Vec3& p0, const Vec3& p1, const Vec3& p2, int levels) {
  if (levels < 0 || levels > 8) throw InputError("flux quadrature levels must be in 0..8");
  const Vec3 e1 = p1 - p0, e2 = p2 - p0;
  const Vec3 e1xe2 = cross(e1, e2);
  return integrate_reference_triangle(levels, [&](double b1, double b2) {
    return projected_curvature_density(surface, p0 + b1 * e1 + b2 * e2, e1xe2);
  });
}

}  // namespace gg
