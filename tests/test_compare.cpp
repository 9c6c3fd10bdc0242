// Discrete against smooth (docs/model.md section 8): the exact flux quadrature against
// Girard's spherical excess and Gauss-Bonnet, the spin-holonomy definition against
// closed forms, and the convergence of the face model on icospheres (force and
// trajectory errors fall under refinement, at measured orders).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/load.h"
#include "studies/compare.h"
#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

using std::numbers::pi;

HalfedgeMesh make_mesh(const Surface& s, int resolution, bool irregular = false) {
  GenerateOptions g;
  g.resolution = resolution;
  g.irregular = irregular;
  g.seed = 3;
  return load_soup(generate_mesh(s, g)).mesh;
}

Vec3 corner(const HalfedgeMesh& m, Index f, int i) { return m.position(m.tail(3 * f + Index(i))); }

// Girard: the spherical triangle of unit vectors a, b, c has area (excess)
// E = 2 atan2(|a . (b x c)|, 1 + a.b + b.c + c.a) (Van Oosterom & Strackee 1983); the
// integral of K = 1/R^2 over its copy on the sphere of radius R is E.
TEST(ExactFaceFlux, MatchesSphericalExcess) {
  for (double R : {0.7, 2.0}) {
    Sphere sphere(R);
    for (int level : {0, 1, 3}) {
      for (bool irregular : {false, true}) {
        const HalfedgeMesh m = make_mesh(sphere, level, irregular);
        double max_rel = 0, total = 0;
        for (Index f = 0; f < m.num_faces(); ++f) {
          const Vec3 a = corner(m, f, 0) / R, b = corner(m, f, 1) / R, c = corner(m, f, 2) / R;
          const double E = 2 * std::atan2(std::abs(dot(a, cross(b, c))), 1 + dot(a, b) + dot(b, c) + dot(c, a));
          const double q = exact_face_flux(sphere, corner(m, f, 0), corner(m, f, 1), corner(m, f, 2), 2);
          max_rel = std::max(max_rel, std::abs(q - E) / E);
          total += q;
        }
        // The degree-5 rule on 16 sub-triangles: error ~h^5 to h^6, measured 9e-7 on the
        // 20 big faces of level 0 (irregular), 2.4e-8 at level 1, 2.7e-11 at level 3
        // (a factor ~37 per level); tolerance 3e-6 * 32^-level, a factor ~3 above.
        const double tol = 3e-6 * std::pow(32.0, -level);
        EXPECT_LT(max_rel, tol) << "R=" << R << " level " << level << " irregular " << irregular;
        EXPECT_NEAR(total, 4 * pi, 4 * pi * tol);
        std::printf("sphere R=%g level %d%s: max relative flux quadrature error %.3g\n", R, level,
                    irregular ? " irregular" : "", max_rel);
      }
    }
  }
}

// The projections of the faces of a closed mesh tile the surface: their exact fluxes sum
// to 2 pi chi (Gauss-Bonnet): 4 pi for the ellipsoid, 0 for the torus.
TEST(ExactFaceFlux, SumsToGaussBonnetOnClosedSurfaces) {
  struct Case {
    std::string spec;
    int resolution;
    double expected;
  };
  for (const Case& c : {Case{"ellipsoid", 3, 4 * pi}, Case{"ellipsoid:a=3,b=1,c=0.5", 4, 4 * pi},
                        Case{"torus", 48, 0.0}, Case{"torus:a=3,b=0.5", 96, 0.0}}) {
    const auto s = parse_surface(c.spec);
    for (bool irregular : {false, true}) {
      const HalfedgeMesh m = make_mesh(*s, c.resolution, irregular);
      double total = 0, total_abs = 0;
      for (Index f = 0; f < m.num_faces(); ++f) {
        const double q = exact_face_flux(*s, corner(m, f, 0), corner(m, f, 1), corner(m, f, 2), 2);
        total += q;
        total_abs += std::abs(q);
      }
      std::printf("%s resolution %d%s: sum of exact face fluxes - 2 pi chi = %.3g\n", c.spec.c_str(), c.resolution,
                  irregular ? " irregular" : "", total - c.expected);
      // Quadrature error (above) times the total |K| area; 1e-8 of it.
      EXPECT_NEAR(total, c.expected, 1e-8 * total_abs) << c.spec;
    }
  }
}

// The vertex model's path is a straight (geodesic) line with no turning: chi_mesh = 0
// exactly, and on the sphere chi_smooth = -L K T / m. The plane: everything exact.
TEST(Compare, HolonomyDefinitionClosedForms) {
  Sphere sphere(1.5);
  const HalfedgeMesh m = make_mesh(sphere, 3);
  CompareOptions o;
  o.fields = {FieldModelKind::vertex, FieldModelKind::face};
  o.mass = 0.8;
  o.spin_momentum = 1.3;
  o.time = 2.0;
  const CompareResult r = compare_with_surface(sphere, m, o);
  ASSERT_EQ(r.fields.size(), 2u);
  const double chi = -o.spin_momentum / (o.mass * 1.5 * 1.5) * o.time;
  EXPECT_NEAR(r.fields[0].holonomy_smooth, chi, 1e-9);
  EXPECT_NEAR(r.fields[0].holonomy_mesh, 0.0, 1e-9);
  // face: the mesh's chi is minus the sum of omega_f over the time spent in each face,
  // close to chi (error measured by the convergence test below).
  EXPECT_NEAR(r.fields[1].holonomy_mesh, chi, 0.05 * std::abs(chi));

  Plane plane(1.0);
  const HalfedgeMesh pm = make_mesh(plane, 8, true);
  CompareOptions po;
  po.time = 0.5;
  po.explicit_start = true;
  po.position = {0.1, -0.2, 0.3};
  po.velocity = {1, 0.5, 0.2};
  const CompareResult pr = compare_with_surface(plane, pm, po);
  EXPECT_LT(pr.fields[0].force_max, 1e-12);
  EXPECT_LT(pr.fields[0].max_distance, 1e-12);
  EXPECT_NEAR(pr.fields[0].holonomy_mesh, 0.0, 1e-12);
  EXPECT_NEAR(pr.start_position.z, 0.0, 0.0);
  EXPECT_NEAR(norm(pr.start_velocity), norm(po.velocity), 1e-15);
}

double fitted_order(const std::vector<double>& h, const std::vector<double>& e) {
  // Least-squares slope of log e against log h.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The spin itself (the marked radius carried by the discrete transport on the mesh and by
// D_t u = omega_a J u on the smooth side): on a flat patch both only spin at omega_a, so
// they agree to rounding whatever omega_a (a flipped omega_a or transport on one side would
// be off by 2 omega_a T = 2.6 rad here); on icospheres of levels 3-6 the angle between them
// at T falls at a fitted order of 1.77 (regular, face model; asserted >= 1.3; the
// irregular ones, 1.15, are in docs/validation.md).
TEST(Compare, SpinDirectionErrorIsZeroOnAPlaneAndConvergesOnIcospheres) {
  Plane plane(1.0);
  const HalfedgeMesh pm = make_mesh(plane, 8, true);
  CompareOptions po;
  po.time = 0.5;
  po.spin_momentum = 2.6;
  po.explicit_start = true;
  po.position = {0.1, -0.2, 0.3};
  po.velocity = {1, 0.5, 0.2};
  EXPECT_LT(std::abs(compare_with_surface(plane, pm, po).fields[0].spin_direction_error), 1e-10);
  Sphere sphere(1.0);
  std::vector<double> h, e;
  for (int level = 3; level <= 6; ++level) {
    const HalfedgeMesh m = make_mesh(sphere, level);
    CompareOptions o;
    const CompareResult r = compare_with_surface(sphere, m, o);
    h.push_back(r.mean_edge_length);
    e.push_back(std::abs(r.fields[0].spin_direction_error));
    std::printf("level %d: spin direction error %.3e\n", level, e.back());
  }
  const double p = fitted_order(h, e);
  std::printf("spin direction error: fitted order %.2f\n", p);
  EXPECT_GE(p, 1.3);
}

// Face model on icospheres of levels 2..6. Force: the pointwise error at the centroids
// has its maximum next to the 12 valence-5 vertices, where Theta_v / A_v does not
// converge (docs/model.md section 8): the max stays ~0.05 while the area-weighted L2 error
// falls at order 1. Trajectory: distance at fixed T falls at a measured order of
// about 1.4-1.9 (irregular from level to level: which faces the path crosses).
TEST(Compare, SphereFaceModelConvergesUnderRefinement) {
  Sphere sphere(1.0);
  std::vector<double> h, force_l2, flux_l2;
  std::vector<std::vector<double>> distance(3);
  const std::vector<double> times = {1.0, 2.0, 3.0};
  for (int level = 2; level <= 6; ++level) {
    const HalfedgeMesh m = make_mesh(sphere, level);
    CompareOptions o;
    o.time = 3.0;
    o.trajectory_samples = 300;
    o.flux_quadrature_levels = 1;
    const CompareResult r0 = compare_with_surface(sphere, m, o);
    h.push_back(r0.mean_edge_length);
    force_l2.push_back(r0.fields[0].force_l2);
    flux_l2.push_back(r0.fields[0].flux_density_l2);
    for (std::size_t i = 0; i < times.size(); ++i) {
      o.time = times[i];
      distance[i].push_back(compare_with_surface(sphere, m, o).fields[0].distance_at_end);
    }
    std::printf("level %d h %.4g: force max %.3e l2 %.3e, flux density l2 %.3e, distance T=1,2,3: %.3e %.3e %.3e\n",
                level, r0.mean_edge_length, r0.fields[0].force_max, force_l2.back(), flux_l2.back(),
                distance[0].back(), distance[1].back(), distance[2].back());
  }
  for (std::size_t i = 1; i < h.size(); ++i) {
    const double p = std::log(force_l2[i - 1] / force_l2[i]) / std::log(h[i - 1] / h[i]);
    // Measured 0.99-1.0 from level 3 on (0.7 for 2 -> 3): order 1, margin 0.3 / 0.2.
    EXPECT_GT(p, i == 1 ? 0.5 : 0.8) << "force l2 order, level " << i + 2;
    EXPECT_LT(p, 1.3) << "force l2 order, level " << i + 2;
  }
  for (std::size_t i = 0; i < times.size(); ++i) {
    const double p = fitted_order(h, distance[i]);
    std::printf("T = %g: fitted trajectory order %.2f\n", times[i], p);
    // Measured 1.4-1.9; asserting at least first order, and a factor 8 over 4 halvings.
    EXPECT_GT(p, 1.0) << "T = " << times[i];
    EXPECT_LT(distance[i].back(), distance[i].front() / 8) << "T = " << times[i];
  }
}

// Every surface, regular and irregular, every field model: the comparison runs, its
// numbers are finite, the exact fluxes of a closed mesh sum to 2 pi chi, and where the
// mesh is developable too (any plane mesh, the regular cylinder grid: K = 0 and no
// angle defect; a jittered cylinder mesh is not developable) the force error is rounding.
TEST(Compare, RunsOnEverySurface) {
  for (const std::string spec : {"plane", "sphere", "ellipsoid", "torus", "cylinder", "cone", "saddle", "catenoid"}) {
    const auto s = parse_surface(spec);
    const bool ico = spec == "sphere" || spec == "ellipsoid";
    for (bool irregular : {false, true}) {
      SCOPED_TRACE(spec + (irregular ? " irregular" : ""));
      const HalfedgeMesh m = make_mesh(*s, ico ? 3 : 16, irregular);
      CompareOptions o;
      o.fields = {FieldModelKind::face, FieldModelKind::linear, FieldModelKind::vertex, FieldModelKind::galerkin};
      o.samples = irregular ? CompareSamples::random : CompareSamples::centroids;
      o.time = 1.0;
      o.speed = 0.5;
      const CompareResult r = compare_with_surface(*s, m, o);
      if (spec == "sphere" || spec == "ellipsoid") EXPECT_NEAR(r.exact_total_flux, 4 * pi, 1e-7);
      if (spec == "torus") EXPECT_NEAR(r.exact_total_flux, 0.0, 1e-7);
      for (const FieldComparison& c : r.fields) {
        for (double x : {c.force_max, c.force_l2, c.flux_max, c.flux_density_l2, c.distance_at_end, c.max_distance,
                         c.holonomy_difference})
          EXPECT_TRUE(std::isfinite(x)) << to_string(c.kind);
        EXPECT_GT(c.end_time, 0.0);
        EXPECT_LE(c.end_time, o.time);
        EXPECT_LE(c.distance_at_end, c.max_distance);
        if (spec == "plane" || (spec == "cylinder" && !irregular)) EXPECT_LT(c.force_max, 1e-12) << to_string(c.kind);
      }
    }
  }
}

TEST(Compare, BadParametersThrow) {
  Sphere sphere(1.0);
  const HalfedgeMesh m = make_mesh(sphere, 1);
  CompareOptions o;
  o.time = 0;
  EXPECT_THROW(compare_with_surface(sphere, m, o), InputError);
  o.time = 1;
  o.mass = -1;
  EXPECT_THROW(compare_with_surface(sphere, m, o), InputError);
  o.mass = 1;
  o.speed = 0;
  EXPECT_THROW(compare_with_surface(sphere, m, o), InputError);
  o.speed = 1;
  o.explicit_start = true;
  o.position = {1, 0, 0};
  o.velocity = {2, 0, 0};  // normal to the sphere there
  EXPECT_THROW(compare_with_surface(sphere, m, o), InputError);
  o.explicit_start = false;
  o.fields.clear();
  EXPECT_THROW(compare_with_surface(sphere, m, o), InputError);
  EXPECT_THROW(parse_compare_samples("everywhere"), UsageError);
  // A mesh oriented against the surface normal (J v = n x v would differ in sign).
  GenerateOptions g;
  g.resolution = 1;
  TriangleSoup flipped = generate_mesh(sphere, g);
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  const HalfedgeMesh fm = load_soup(flipped).mesh;
  EXPECT_THROW(compare_with_surface(sphere, fm, CompareOptions{}), InputError);
  EXPECT_THROW(exact_face_flux(sphere, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, -1), InputError);
}

}  // namespace
}  // namespace gg
