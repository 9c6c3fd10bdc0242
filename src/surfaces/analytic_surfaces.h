// The concrete analytic surfaces of docs/model.md section 7 and their conventions. Each
// parametrisation point(u, v) is oriented so that point_du x point_dv points along
// normal(); angles u are in [0, 2 pi) (periodic).
//
//   plane:size=s        z = 0, patch [-s, s]^2; u = x, v = y; normal +z; K = 0.
//   sphere:R=R          |p| = R; u longitude, v latitude in [-pi/2, pi/2]; K = 1/R^2.
//   ellipsoid:a,b,c     x^2/a^2 + y^2/b^2 + z^2/c^2 = 1; point (a cos v cos u,
//                       b cos v sin u, c sin v); K = 1 / (a^2 b^2 c^2 |p/abc^2|^4)
//                       i.e. 1 / (a b c (x^2/a^4 + y^2/b^4 + z^2/c^4))^2.
//   torus:a,b           ((a + b cos v) cos u, (a + b cos v) sin u, b sin v), 0 < b < a
//                       (no spindle torus); K = cos v / (b (a + b cos v)).
//   cylinder:r,h        x^2 + y^2 = r^2, open patch z in [-h/2, h/2]; v = z; K = 0.
//   cone:r,h            apex (0, 0, h), open base circle of radius r at z = 0;
//                       v in [0, 1] from base to apex: ((1-v) r cos u, (1-v) r sin u,
//                       v h); K = 0 away from the apex, which concentrates the angle
//                       defect 2 pi (1 - r / sqrt(r^2 + h^2)).
//   saddle:c,size       z = c x y over [-size, size]^2; u = x, v = y; normal with +z
//                       component; K = -c^2 / (1 + c^2 (x^2 + y^2))^2.
//   catenoid:c,h        x^2 + y^2 = c^2 cosh^2(z / c), patch z in [-h/2, h/2]; v = z;
//                       normal away from the axis; K = -1 / (c^2 cosh^4(z / c)).
//
// Shape operators S w = D_w n (tangent w), derived per surface (exact):
//   plane 0; sphere w / R; ellipsoid P diag(1/a^2, 1/b^2, 1/c^2) P w / |p / e^2|;
//   torus (cos v / rho) e_u e_u^T + (1 / b) e_v e_v^T (rho = a + b cos v, e_u, e_v the
//   unit parameter directions); cylinder (1 / r) e_u e_u^T; cone (h / (L rho)) e_u e_u^T
//   (L the slant length, zero along the generators); saddle P H P / |grad F| with
//   F = z - c x y, H = -c (e_x e_y^T + e_y e_x^T); catenoid P H P / cosh(z / c) with
//   F = rho - c cosh(z / c), H = (I_xy - rhat rhat^T) / rho - (cosh(z / c) / c) e_z e_z^T.
//
// closest_point and distance of a patch refer to the whole surface it is cut from (the
// infinite plane, cylinder, graph and catenoid; the infinite one-sheeted cone below its
// apex): the patch bounds only the parametrisation domain and the generated mesh.
// Closest points are in closed form for plane, sphere, cylinder, torus and cone; the
// ellipsoid uses a robust bisection on the Lagrange multiplier (converged to the last
// bit); saddle and catenoid a safeguarded Newton iteration, accurate to ~1e-14 for
// points closer to the surface than its smallest radius of curvature. A point with no
// unique closest point (the centre of a sphere, a point on an axis) gets one of them.
#pragma once

#include "surfaces/surface.h"

namespace gg {

class Plane final : public Surface {
 public:
  explicit Plane(double size = 1);
  double size() const { return size_; }
  std::string name() const override { return "plane"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return false; }
  double scale() const override { return size_; }
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double size_;
};

class Sphere final : public Surface {
 public:
  explicit Sphere(double radius = 1);
  double radius() const { return radius_; }
  std::string name() const override { return "sphere"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return true; }
  double scale() const override { return radius_; }
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double radius_;
};

class Ellipsoid final : public Surface {
 public:
  Ellipsoid(double a = 1, double b = 1.5, double c = 2);
  double a() const { return a_; }
  double b() const { return b_; }
  double c() const { return c_; }
  std::string name() const override { return "ellipsoid"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return true; }
  double scale() const override;
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double a_, b_, c_;
};

class Torus final : public Surface {
 public:
  Torus(double a = 2, double b = 1);  // a: centre-circle radius, b: tube radius
  double a() const { return a_; }
  double b() const { return b_; }
  std::string name() const override { return "torus"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return true; }
  double scale() const override { return a_ + b_; }
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double a_, b_;
};

class Cylinder final : public Surface {
 public:
  Cylinder(double r = 1, double h = 2);
  double r() const { return r_; }
  double h() const { return h_; }
  std::string name() const override { return "cylinder"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return false; }
  double scale() const override;
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double r_, h_;
};

class Cone final : public Surface {
 public:
  Cone(double r = 1, double h = 2);  // base radius, height of the apex above the base
  double r() const { return r_; }
  double h() const { return h_; }
  Vec3 apex() const { return {0, 0, h_}; }
  double slant_length() const;  // sqrt(r^2 + h^2)
  // The curvature the apex concentrates: 2 pi - (cone angle) = 2 pi (1 - r / slant).
  double apex_angle_defect() const;
  std::string name() const override { return "cone"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  // At the apex itself (no tangent plane) returns +z.
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;  // 0
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return false; }
  double scale() const override;
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double r_, h_;
};

class Saddle final : public Surface {
 public:
  Saddle(double c = 1, double size = 1);
  double c() const { return c_; }
  double size() const { return size_; }
  std::string name() const override { return "saddle"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return false; }
  double scale() const override;
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double c_, size_;
};

class Catenoid final : public Surface {
 public:
  Catenoid(double c = 1, double h = 1);  // waist radius, height of the patch
  double c() const { return c_; }
  double h() const { return h_; }
  std::string name() const override { return "catenoid"; }
  std::string spec() const override;
  Vec3 closest_point(const Vec3& p) const override;
  Vec3 normal(const Vec3& on_surface) const override;
  double gaussian_curvature(const Vec3& on_surface) const override;
  Vec3 shape_operator(const Vec3& on_surface, const Vec3& w) const override;
  double distance(const Vec3& p) const override;
  bool closed() const override { return false; }
  double scale() const override;
  ParameterDomain domain() const override;
  Vec3 point(double u, double v) const override;
  Vec3 point_du(double u, double v) const override;
  Vec3 point_dv(double u, double v) const override;

 private:
  double c_, h_;
};

}  // namespace gg
