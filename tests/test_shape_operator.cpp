// The shape operator of the analytic surfaces (docs/model.md section 7): S w = D_w n against
// central differences of the independent normal() along the parametrisation, symmetry,
// tangency, det S = gaussian_curvature() on the tangent plane, and the sign convention.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

const std::vector<std::string> kSpecs = {
    "plane",           "sphere",           "ellipsoid",         "torus",
    "cylinder",        "cone",             "saddle",            "catenoid",
    "sphere:R=2.5",    "ellipsoid:a=3,b=1,c=0.5", "torus:a=3,b=0.5", "cylinder:r=0.3,h=4",
    "cone:r=2,h=0.5",  "cone:r=0.3,h=3",   "saddle:c=2,size=0.5", "catenoid:c=0.5,h=2",
};

// Random parameter points, away from the poles of the (u, v) sphere / ellipsoid charts
// and from the cone's apex, where the parametrisation degenerates.
std::vector<std::pair<double, double>> sample_parameters(const Surface& s, unsigned seed, int count) {
  const ParameterDomain d = s.domain();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < count; ++i) {
    const double u = d.u_min + (d.u_max - d.u_min) * U(rng);
    double fv = U(rng);
    fv = 0.05 + 0.9 * fv;
    out.emplace_back(u, d.v_min + (d.v_max - d.v_min) * fv);
  }
  return out;
}

// Largest |principal curvature| scale: 1 / (smallest length of the surface's shape);
// used to make the tolerances relative.
double curvature_scale(const Surface& s, const Vec3& p) {
  const Vec3 n = s.normal(p);
  Vec3 a = std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  a = normalized(a - dot(a, n) * n);
  const Vec3 b = cross(n, a);
  return std::max({1.0 / s.scale(), norm(s.shape_operator(p, a)), norm(s.shape_operator(p, b))});
}

TEST(ShapeOperator, MatchesFiniteDifferencesOfTheNormal) {
  for (const std::string& spec : kSpecs) {
    SCOPED_TRACE(spec);
    const auto s = parse_surface(spec);
    for (const auto& [u, v] : sample_parameters(*s, 7, 50)) {
      const Vec3 p = s->point(u, v);
      // Central differences, step h = 1e-5 of the domain: truncation ~h^2 |n'''| ~ 1e-10
      // and rounding ~1e-16 / h ~ 1e-11, relative to the curvature scale; 1e-7 leaves
      // a factor 100 for the larger third derivatives of the steep variants.
      const ParameterDomain d = s->domain();
      const double hu = 1e-5 * (d.u_max - d.u_min), hv = 1e-5 * (d.v_max - d.v_min);
      const Vec3 dn_du = (s->normal(s->point(u + hu, v)) - s->normal(s->point(u - hu, v))) / (2 * hu);
      const Vec3 dn_dv = (s->normal(s->point(u, v + hv)) - s->normal(s->point(u, v - hv))) / (2 * hv);
      const double k = curvature_scale(*s, p);
      const Vec3 xu = s->point_du(u, v), xv = s->point_dv(u, v);
      EXPECT_LT(norm(s->shape_operator(p, xu) - dn_du), 1e-7 * k * norm(xu)) << u << " " << v;
      EXPECT_LT(norm(s->shape_operator(p, xv) - dn_dv), 1e-7 * k * norm(xv)) << u << " " << v;
    }
  }
}

TEST(ShapeOperator, SymmetricTangentAndDeterminantIsGaussianCurvature) {
  for (const std::string& spec : kSpecs) {
    SCOPED_TRACE(spec);
    const auto s = parse_surface(spec);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> N(0.0, 1.0);
    for (const auto& [u, v] : sample_parameters(*s, 3, 50)) {
      const Vec3 p = s->point(u, v);
      const Vec3 n = s->normal(p);
      const double k = curvature_scale(*s, p);
      // Orthonormal tangent basis.
      Vec3 a{N(rng), N(rng), N(rng)};
      a = normalized(a - dot(a, n) * n);
      const Vec3 b = cross(n, a);
      const Vec3 Sa = s->shape_operator(p, a), Sb = s->shape_operator(p, b);
      // Rounding of a few dozen operations: 1e-13 of the curvature scale.
      EXPECT_LT(std::abs(dot(Sa, n)), 1e-13 * k);
      EXPECT_LT(std::abs(dot(a, Sb) - dot(b, Sa)), 1e-13 * k);
      // A normal component of w is ignored.
      EXPECT_LT(norm(s->shape_operator(p, a + 3.0 * n) - Sa), 1e-13 * k);
      const double det = dot(a, Sa) * dot(b, Sb) - dot(a, Sb) * dot(b, Sa);
      EXPECT_NEAR(det, s->gaussian_curvature(p), 1e-12 * k * k);
      EXPECT_DOUBLE_EQ(s->second_fundamental_form(p, a), dot(a, Sa));
    }
  }
}

// Sign: with the outward normal of a sphere S = P / R, so a great circle with speed |v|
// has normal acceleration -II(v, v) n = -(|v|^2 / R) n, towards the centre.
TEST(ShapeOperator, SphereSignConvention) {
  for (double R : {0.5, 1.0, 3.0}) {
    Sphere s(R);
    const Vec3 p = s.point(0.3, 0.4);
    const Vec3 v = 2.0 * s.point_du(0.3, 0.4);
    EXPECT_NEAR(s.second_fundamental_form(p, v), norm2(v) / R, 1e-14 * norm2(v) / R);
  }
}

}  // namespace
}  // namespace gg
