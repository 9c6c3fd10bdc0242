// Analytic surfaces and their mesh generators (docs/model.md section 7): parsing of specs,
// the exactness of point / normal / curvature / closest point against independent
// computations, and the topology, orientation and quality of every generated mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/quadrature/gauss.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "mesh/mesh_info.h"
#include "mesh/validate.h"
#include "support/test_support.h"
#include "surfaces/analytic_surfaces.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

using std::numbers::pi;

// Every surface with its defaults, plus variants with other proportions (a thin
// cylinder whose height is its longest direction, a flat cone, a steep saddle, ...).
const std::vector<std::string> kSpecs = {
    "plane",           "sphere",           "ellipsoid",         "torus",
    "cylinder",        "cone",             "saddle",            "catenoid",
    "plane:size=3",    "sphere:R=2.5",     "ellipsoid:a=3,b=1,c=0.5",
    "torus:a=3,b=0.5", "cylinder:r=0.3,h=4", "cone:r=2,h=0.5", "cone:r=0.3,h=3",
    "saddle:c=2,size=0.5", "catenoid:c=0.5,h=2",
};

bool is_icosphere(const Surface& s) { return s.name() == "sphere" || s.name() == "ellipsoid"; }

// Euler characteristic and number of boundary loops of each surface (patch).
struct Topology {
  long chi;
  Index boundary_loops;
};
Topology expected_topology(const Surface& s) {
  const std::string n = s.name();
  if (n == "sphere" || n == "ellipsoid") return {2, 0};
  if (n == "torus") return {0, 0};
  if (n == "cylinder" || n == "catenoid") return {0, 2};
  return {1, 1};  // plane, saddle, cone: a disk
}

// Distance below which a point is taken as on the surface: 1e-12 of its size
// (rounding of a few operations on coordinates of that size is ~1e-15 relative).
double on_surface_tolerance(const Surface& s) { return 1e-12 * s.scale(); }

// Smallest principal radius of curvature (or a length below it) over the patch: points
// closer than this to the surface have a unique foot on it.
double focal_bound(const Surface& s) {
  const std::string n = s.name();
  if (n == "sphere") return dynamic_cast<const Sphere&>(s).radius();
  if (n == "ellipsoid") {
    const auto& e = dynamic_cast<const Ellipsoid&>(s);
    const double lo = std::min({e.a(), e.b(), e.c()}), hi = std::max({e.a(), e.b(), e.c()});
    return lo * lo / hi;
  }
  if (n == "torus") return dynamic_cast<const Torus&>(s).b();
  if (n == "cylinder") return dynamic_cast<const Cylinder&>(s).r();
  if (n == "saddle") {
    const auto& sd = dynamic_cast<const Saddle&>(s);
    return std::min(sd.size(), 1 / sd.c());
  }
  if (n == "catenoid") return dynamic_cast<const Catenoid&>(s).c();
  if (n == "cone") return std::min(dynamic_cast<const Cone&>(s).r(), dynamic_cast<const Cone&>(s).h());
  return s.scale();  // plane
}

// Parameters (u, v) uniformly inside the domain, away from the singular lines (the
// poles of sphere and ellipsoid, the apex of the cone) by 5% of the range.
std::vector<std::pair<double, double>> sample_parameters(const Surface& s, int count, unsigned seed) {
  const ParameterDomain d = s.domain();
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  const double margin = 0.05 * (d.v_max - d.v_min);
  std::vector<std::pair<double, double>> out;
  for (int i = 0; i < count; ++i) {
    const double u = d.u_min + (d.u_max - d.u_min) * uniform();
    const double v = d.v_min + margin + (d.v_max - d.v_min - 2 * margin) * uniform();
    out.emplace_back(u, v);
  }
  return out;
}

// --- parsing -------------------------------------------------------------------------

TEST(ParseSurface, NameAloneGivesTheDefaultsOfCliMd) {
  EXPECT_EQ(parse_surface("plane")->spec(), "plane:size=1");
  EXPECT_EQ(parse_surface("sphere")->spec(), "sphere:R=1");
  EXPECT_EQ(parse_surface("ellipsoid")->spec(), "ellipsoid:a=1,b=1.5,c=2");
  EXPECT_EQ(parse_surface("torus")->spec(), "torus:a=2,b=1");
  EXPECT_EQ(parse_surface("cylinder")->spec(), "cylinder:r=1,h=2");
  EXPECT_EQ(parse_surface("cone")->spec(), "cone:r=1,h=2");
  EXPECT_EQ(parse_surface("saddle")->spec(), "saddle:c=1,size=1");
  EXPECT_EQ(parse_surface("catenoid")->spec(), "catenoid:c=1,h=1");
}

TEST(ParseSurface, SpecRoundTripsAndKeysCanBePartialOrReordered) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    EXPECT_EQ(parse_surface(s->spec())->spec(), s->spec()) << spec;
  }
  EXPECT_EQ(parse_surface("torus:b=0.5,a=3")->spec(), "torus:a=3,b=0.5");
  EXPECT_EQ(parse_surface("ellipsoid:c=4")->spec(), "ellipsoid:a=1,b=1.5,c=4");
  EXPECT_EQ(parse_surface("sphere:R=1e-3")->spec(), "sphere:R=0.001");
}

TEST(ParseSurface, BadSpecsAreUsageErrors) {
  const std::vector<std::string> bad = {
      "", "blob", "Sphere", "sphere:", "sphere:R", "sphere:R=", "sphere:=1", "sphere:R=abc",
      "sphere:R=1x", "sphere:R= 1", "sphere:R=-1", "sphere:R=0", "sphere:R=nan", "sphere:R=inf",
      "sphere:R=1e999", "sphere:Q=1", "sphere:R=1,R=2", "sphere:R=1,", "sphere:R=1;a=2",
      "torus:a=1,b=1", "torus:a=1,b=2", "torus:b=3", "torus:a=-2", "ellipsoid:a=0",
      "ellipsoid:d=1", "cylinder:r=1,h=0", "cone:h=-2", "saddle:c=nan", "saddle:size=0",
      "catenoid:c=1,h=2000", "catenoid:c=0", "plane:size=-1", "plane:R=1"};
  for (const std::string& spec : bad) {
    try {
      parse_surface(spec);
      ADD_FAILURE() << "accepted: '" << spec << "'";
    } catch (const UsageError& e) {
      EXPECT_GT(std::string(e.what()).size(), 10u) << spec;
    }
  }
}

TEST(ParseSurface, MessagesNameTheProblem) {
  auto message = [](const std::string& spec) {
    try {
      parse_surface(spec);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("blob").find("unknown surface 'blob'"), std::string::npos);
  EXPECT_NE(message("sphere:Q=1").find("unknown key 'Q'"), std::string::npos);
  EXPECT_NE(message("sphere:R=abc").find("not a number"), std::string::npos);
  EXPECT_NE(message("sphere:R=-1").find("positive"), std::string::npos);
  EXPECT_NE(message("torus:a=1,b=2").find("smaller than a"), std::string::npos);
}

// --- the analytic surfaces -----------------------------------------------------------

TEST(AnalyticSurface, ParametrisationLiesOnTheSurfaceAndDerivativesMatchDifferences) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    const ParameterDomain d = s->domain();
    // Central differences with step k: truncation k^2 |X'''| / 6 ~ 1e-12 relative for
    // k = 1e-6 of the range, rounding eps |X| / k ~ 1e-10: tolerance 1e-8 of the scale.
    const double ku = 1e-6 * (d.u_max - d.u_min), kv = 1e-6 * (d.v_max - d.v_min);
    for (auto [u, v] : sample_parameters(*s, 200, 11)) {
      const Vec3 p = s->point(u, v);
      EXPECT_LT(std::abs(s->distance(p)), on_surface_tolerance(*s)) << spec;
      EXPECT_LT(norm(s->closest_point(p) - p), on_surface_tolerance(*s)) << spec;
      const Vec3 du = (s->point(u + ku, v) - s->point(u - ku, v)) / (2 * ku);
      const Vec3 dv = (s->point(u, v + kv) - s->point(u, v - kv)) / (2 * kv);
      EXPECT_LT(norm(du - s->point_du(u, v)), 1e-8 * s->scale()) << spec;
      EXPECT_LT(norm(dv - s->point_dv(u, v)), 1e-8 * s->scale()) << spec;
      // The parametrisation is oriented along normal(), which is a unit vector.
      const Vec3 n = s->normal(p);
      EXPECT_NEAR(norm(n), 1, 1e-14) << spec;
      EXPECT_NEAR(dot(s->parametric_normal(u, v), n), 1, 1e-12) << spec;
    }
  }
}

// K from the first and second fundamental forms of the parametrisation, by finite
// differences: K = (L N - M^2) / (E G - F^2). Independent of gaussian_curvature().
TEST(AnalyticSurface, GaussianCurvatureMatchesFundamentalFormsByFiniteDifferences) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    const ParameterDomain d = s->domain();
    // Second differences with step k = 1e-4 of the range: truncation k^2 |X''''| / 12
    // ~ 1e-9, rounding eps |X| / k^2 ~ 2e-8 relative to the second derivatives, so K
    // agrees to ~1e-6 of its natural size 1/scale^2 (or of |K|, if larger).
    const double ku = 1e-4 * (d.u_max - d.u_min), kv = 1e-4 * (d.v_max - d.v_min);
    for (auto [u, v] : sample_parameters(*s, 100, 12)) {
      auto X = [&](double du, double dv) { return s->point(u + du, v + dv); };
      const Vec3 x0 = X(0, 0);
      const Vec3 xu = (X(ku, 0) - X(-ku, 0)) / (2 * ku), xv = (X(0, kv) - X(0, -kv)) / (2 * kv);
      const Vec3 xuu = (X(ku, 0) - 2 * x0 + X(-ku, 0)) / (ku * ku);
      const Vec3 xvv = (X(0, kv) - 2 * x0 + X(0, -kv)) / (kv * kv);
      const Vec3 xuv = (X(ku, kv) - X(ku, -kv) - X(-ku, kv) + X(-ku, -kv)) / (4 * ku * kv);
      const Vec3 n = normalized(cross(xu, xv));
      const double E = dot(xu, xu), F = dot(xu, xv), G = dot(xv, xv);
      const double L = dot(xuu, n), M = dot(xuv, n), N = dot(xvv, n);
      const double K_fd = (L * N - M * M) / (E * G - F * F);
      const double K = s->gaussian_curvature(x0);
      const double natural = 1 / (s->scale() * s->scale());
      EXPECT_NEAR(K, K_fd, 1e-6 * std::max(natural, std::abs(K))) << spec << " at " << u << "," << v;
    }
  }
}

// Total curvature: integral of K dA over the whole parameter domain, Gauss-Legendre in
// each direction on 16 panels (far more accurate than the 1e-9 asked).
double total_curvature(const Surface& s) {
  const ParameterDomain d = s.domain();
  using Gauss = boost::math::quadrature::gauss<double, 20>;
  auto panels = [](double a, double b, const std::function<double(double)>& f) {
    constexpr int kPanels = 16;
    double sum = 0;
    for (int i = 0; i < kPanels; ++i)
      sum += Gauss::integrate(f, a + (b - a) * i / kPanels, a + (b - a) * (i + 1) / kPanels);
    return sum;
  };
  return panels(d.v_min, d.v_max, [&](double v) {
    return panels(d.u_min, d.u_max, [&](double u) {
      return s.gaussian_curvature(s.point(u, v)) * norm(cross(s.point_du(u, v), s.point_dv(u, v)));
    });
  });
}

TEST(AnalyticSurface, TotalCurvatureMatchesGaussBonnetAndClosedForms) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    const std::string n = s->name();
    double expected = 0;  // plane, cylinder, cone (away from the apex): flat
    if (n == "sphere" || n == "ellipsoid") expected = 4 * pi;  // Gauss-Bonnet, chi = 2
    if (n == "torus") expected = 0;                            // chi = 0
    if (n == "catenoid") {
      // int -1/(c^2 cosh^4) * c cosh^2 du dz = -(2 pi / c) int sech^2(z/c) dz.
      const auto& c = dynamic_cast<const Catenoid&>(*s);
      expected = -4 * pi * std::tanh(c.h() / (2 * c.c()));
    }
    if (n == "saddle") {
      // With X = c x: -int_{[-A,A]^2} (1 + X^2 + Y^2)^{-3/2} = -4 atan(A^2 / sqrt(1 + 2 A^2)),
      // the solid angle of a square seen from unit height; A = c size.
      const auto& sd = dynamic_cast<const Saddle&>(*s);
      const double A = sd.c() * sd.size();
      expected = -4 * std::atan(A * A / std::sqrt(1 + 2 * A * A));
    }
    EXPECT_NEAR(total_curvature(*s), expected, 1e-9) << spec;
  }
}

TEST(AnalyticSurface, ClosestPointOfNearbyPointsIsTheFootOfTheNormal) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    std::mt19937_64 rng(13);
    auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
    for (auto [u, v] : sample_parameters(*s, 300, 14)) {
      const Vec3 foot = s->point(u, v);
      const Vec3 n = s->normal(foot);
      // Offsets up to 0.3 of the focal distance (for the cone: of the distance to the
      // axis along the normal), where the foot is the unique closest point.
      double reach = 0.3 * focal_bound(*s);
      if (s->name() == "cone") reach = 0.3 * std::hypot(foot.x, foot.y);
      const double delta = reach * (2 * uniform() - 1);
      const Vec3 p = foot + delta * n;
      const Vec3 c = s->closest_point(p);
      // ~1e-14 relative: a few roundings in the closed forms, Newton converged.
      EXPECT_LT(norm(c - foot), 1e-13 * s->scale()) << spec << " delta " << delta;
      EXPECT_LT(std::abs(s->distance(c)), on_surface_tolerance(*s)) << spec;
      EXPECT_LT(norm(cross(p - c, s->normal(c))), 1e-13 * s->scale()) << spec;
      // distance() is exact where it is a closed form; first order (error ~ delta^2 /
      // focal distance) for the ellipsoid, saddle and catenoid.
      const std::string nm = s->name();
      const bool exact = nm == "plane" || nm == "sphere" || nm == "torus" || nm == "cylinder" || nm == "cone";
      const double tol = exact ? 1e-13 * s->scale() : 2 * delta * delta / focal_bound(*s) + 1e-13 * s->scale();
      EXPECT_NEAR(s->distance(p), delta, tol) << spec;
    }
  }
}

TEST(AnalyticSurface, ClosestPointOfFarPointsIsOnTheSurfaceAndNoFartherThanAnySample) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    std::vector<Vec3> samples;
    for (auto [u, v] : sample_parameters(*s, 4000, 15)) samples.push_back(s->point(u, v));
    std::mt19937_64 rng(16);
    auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
    std::vector<Vec3> points = {{0, 0, 0}, {0, 0, 1}, {0, 0, -1}, {1, 0, 0}};
    for (int i = 0; i < 100; ++i)
      points.push_back(1.5 * s->scale() * Vec3{2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1});
    for (const Vec3& p : points) {
      const Vec3 c = s->closest_point(p);
      ASSERT_TRUE(is_finite(c)) << spec;
      EXPECT_LT(std::abs(s->distance(c)), 1e-11 * s->scale()) << spec << " p " << p.x << "," << p.y << "," << p.z;
      double best = 1e300;
      for (const Vec3& q : samples) best = std::min(best, norm(p - q));
      // The samples lie on (a patch of) the surface, so none can be closer.
      EXPECT_LE(norm(p - c), best + 1e-12 * s->scale()) << spec << " p " << p.x << "," << p.y << "," << p.z;
    }
  }
}

TEST(AnalyticSurface, ClosestPointIsFiniteAndOnTheSurfaceFromNearTheCentreToFarAway) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    std::mt19937_64 rng(17);
    auto uniform = [&] { return double(rng() >> 11) * 0x1.0p-53; };
    for (int i = 0; i < 3000; ++i) {
      // Boxes from 1e-3 to 1e2 of the scale; some points on coordinate planes and axes,
      // some just off them (the ellipsoid's degenerate cases).
      const double box = s->scale() * std::pow(10.0, -3 + 5 * uniform());
      Vec3 p = box * Vec3{2 * uniform() - 1, 2 * uniform() - 1, 2 * uniform() - 1};
      if (i % 5 == 0) p.x = 0;
      if (i % 7 == 0) p.y = 0;
      if (i % 11 == 0) p.z = 0;
      if (i % 13 == 0) p.z = 1e-13 * s->scale();
      const Vec3 c = s->closest_point(p);
      ASSERT_TRUE(is_finite(c)) << spec << " p " << p.x << "," << p.y << "," << p.z;
      // Relative to the larger of the surface and the point: the closed forms and the
      // iterations lose a few ulps of |p| far away.
      const double size = std::max(s->scale(), norm(p));
      EXPECT_LT(std::abs(s->distance(c)), 1e-13 * size) << spec << " p " << p.x << "," << p.y << "," << p.z;
      // A projection: a point on the surface is its own closest point.
      EXPECT_LT(norm(s->closest_point(c) - c), 1e-13 * size) << spec;
    }
  }
}

TEST(AnalyticSurface, ConeApexConcentratesTheAngleDefectOfItsDevelopment) {
  // The development of the cone is a sector of angle 2 pi r / L.
  const Cone cone(1, 2);
  EXPECT_NEAR(cone.apex_angle_defect(), 2 * pi - 2 * pi / std::sqrt(5.0), 1e-15);
  EXPECT_EQ(cone.closest_point({0, 0, 5}), cone.apex());
  EXPECT_EQ(cone.gaussian_curvature(cone.point(1, 0.5)), 0);
}

// --- generated meshes ----------------------------------------------------------------

// Resolutions from the coarsest allowed up. A torus of 3 x 3 segments is a valid mesh
// but too coarse for its face normals to agree with the surface's (a triangular tube
// cross-section), so the torus starts at 7 (still only 3 segments around the tube).
std::vector<int> resolutions_for(const Surface& s) {
  if (is_icosphere(s)) return {0, 1, 3};
  if (s.name() == "torus") return {7, 12, 24};
  return {3, 7, 24};
}

double signed_volume(const TriangleSoup& m) {
  double v = 0;
  for (const Triangle& t : m.triangles)
    v += dot(m.positions[t[0]], cross(m.positions[t[1]], m.positions[t[2]])) / 6;
  return v;
}

double min_angle(const TriangleSoup& m) {
  double lo = pi;
  for (const Triangle& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    lo = std::min({lo, angle_between(b - a, c - a), angle_between(c - b, a - b), angle_between(a - c, b - c)});
  }
  return lo;
}

// Is p on the boundary curve of the patch (to rounding)?
bool on_patch_boundary(const Surface& s, const Vec3& p) {
  const double tol = on_surface_tolerance(s);
  const std::string n = s.name();
  if (n == "plane" || n == "saddle") {
    const double size = s.domain().u_max;
    return std::abs(std::abs(p.x) - size) < tol || std::abs(std::abs(p.y) - size) < tol;
  }
  if (n == "cylinder" || n == "catenoid") return std::abs(std::abs(p.z) - s.domain().v_max) < tol;
  if (n == "cone") return std::abs(p.z) < tol;
  return false;
}

// Is p inside the patch (the closed parameter domain)?
bool inside_patch(const Surface& s, const Vec3& p) {
  const double tol = on_surface_tolerance(s);
  const std::string n = s.name();
  if (n == "plane" || n == "saddle") {
    const double size = s.domain().u_max;
    return std::abs(p.x) <= size + tol && std::abs(p.y) <= size + tol;
  }
  if (n == "cylinder" || n == "catenoid") return std::abs(p.z) <= s.domain().v_max + tol;
  if (n == "cone") return p.z >= -tol && p.z <= dynamic_cast<const Cone&>(s).h() + tol;
  return true;
}

void check_generated_mesh(const Surface& s, const TriangleSoup& m, const std::string& what,
                          double regular_min_angle) {
  SCOPED_TRACE(what);
  ASSERT_FALSE(m.triangles.empty());
  for (const Vec3& p : m.positions) {
    ASSERT_LT(std::abs(s.distance(p)), on_surface_tolerance(s)) << p.x << "," << p.y << "," << p.z;
    ASSERT_TRUE(inside_patch(s, p));
  }
  // Manifold, consistently oriented, no degenerate or duplicate face: the validator
  // finds nothing (it also refuses inward closed components).
  const ValidationReport report = validate(m);
  for (const Finding& f : report.findings) ADD_FAILURE() << f.describe();
  const HalfedgeMesh mesh = HalfedgeMesh::build(m);
  const long chi = long(mesh.num_vertices()) - long(mesh.num_edges()) + long(mesh.num_faces());
  const Topology topo = expected_topology(s);
  EXPECT_EQ(chi, topo.chi);
  const MeshInfo info = mesh_info(mesh);
  EXPECT_EQ(info.euler_characteristic, topo.chi);
  EXPECT_EQ(info.boundary_loops, topo.boundary_loops);
  EXPECT_EQ(info.components.size(), 1u);
  EXPECT_EQ(info.isolated_vertices, 0u);
  if (s.closed()) EXPECT_GT(signed_volume(m), 0);
  // Boundary vertices stay on the boundary curve of the patch.
  for (Index v = 0; v < mesh.num_vertices(); ++v)
    if (mesh.is_boundary_vertex(v)) EXPECT_TRUE(on_patch_boundary(s, mesh.position(v))) << "vertex " << v;
  // Face normals agree with the surface normal at the foot of the centroid: never
  // flipped, and close for all but the coarsest meshes.
  double worst = 1;
  for (const Triangle& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const Vec3 nf = normalized(cross(b - a, c - a));
    worst = std::min(worst, dot(nf, s.normal(s.closest_point((a + b + c) / 3))));
  }
  EXPECT_GT(worst, 0);
  if (m.triangles.size() >= 1000) EXPECT_GT(worst, 0.8);  // no face tilted by 37 degrees
  // Quality: the jitter keeps min(15 degrees, the regular mesh's smallest angle).
  const double bound = std::min(kIrregularMinAngleDegrees * pi / 180, regular_min_angle);
  EXPECT_GE(min_angle(m), bound - 1e-12);
}

TEST(GenerateMesh, EveryRegularAndIrregularMeshIsExactOrientedAndOfTheRightTopology) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    for (int res : resolutions_for(*s)) {
      GenerateOptions o;
      o.resolution = res;
      const TriangleSoup regular = generate_mesh(*s, o);
      const double regular_min = min_angle(regular);
      check_generated_mesh(*s, regular, spec + " regular " + std::to_string(res), regular_min);
      for (unsigned long long seed : {1ull, 2ull, 12345ull}) {
        o.irregular = true;
        o.seed = seed;
        const TriangleSoup irregular = generate_mesh(*s, o);
        check_generated_mesh(*s, irregular,
                             spec + " irregular " + std::to_string(res) + " seed " + std::to_string(seed),
                             regular_min);
        ASSERT_EQ(irregular.triangles, regular.triangles);
        // The jitter does move most vertices that may move.
        std::size_t moved = 0;
        for (std::size_t v = 0; v < regular.positions.size(); ++v)
          moved += !(regular.positions[v] == irregular.positions[v]);
        if (res > 3 || is_icosphere(*s)) EXPECT_GT(moved, regular.positions.size() / 2) << spec << " " << res;
      }
    }
  }
}

TEST(GenerateMesh, RegularMeshesOfTheDefaultSurfacesHaveNoAngleBelowTheIrregularBound) {
  for (const char* spec : {"plane", "sphere", "ellipsoid", "torus", "cylinder", "cone", "saddle", "catenoid"}) {
    const auto s = parse_surface(spec);
    GenerateOptions o;
    o.resolution = is_icosphere(*s) ? 4 : 32;
    EXPECT_GE(min_angle(generate_mesh(*s, o)), kIrregularMinAngleDegrees * pi / 180) << spec;
  }
}

TEST(GenerateMesh, SameSeedSameMeshOtherSeedOtherMesh) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    GenerateOptions o;
    o.resolution = is_icosphere(*s) ? 2 : 12;
    o.irregular = true;
    o.seed = 7;
    const TriangleSoup a = generate_mesh(*s, o), b = generate_mesh(*s, o);
    EXPECT_EQ(a.positions, b.positions) << spec;
    EXPECT_EQ(a.triangles, b.triangles) << spec;
    o.seed = 8;
    const TriangleSoup c = generate_mesh(*s, o);
    EXPECT_NE(a.positions, c.positions) << spec;
  }
}

TEST(GenerateMesh, IcosphereCountsAndExactness) {
  for (int level = 0; level <= 6; ++level) {
    const TriangleSoup m = unit_icosphere(level);
    const std::size_t f = 20u << (2 * level);
    EXPECT_EQ(m.triangles.size(), f);
    EXPECT_EQ(m.positions.size(), f / 2 + 2);  // V = F/2 + 2 on a closed genus-0 mesh
    for (const Vec3& p : m.positions) ASSERT_NEAR(norm(p), 1, 1e-15);
  }
  // The benchmark size: 1,310,720 faces.
  const TriangleSoup big = unit_icosphere(8);
  EXPECT_EQ(big.triangles.size(), 1310720u);
  EXPECT_EQ(big.positions.size(), 655362u);
  // An icosphere inscribed in a sphere or ellipsoid encloses a little less volume.
  for (const char* spec : {"sphere:R=2", "ellipsoid"}) {
    const auto s = parse_surface(spec);
    GenerateOptions o;
    o.resolution = 4;
    const double v = signed_volume(generate_mesh(*s, o));
    double exact = 0;
    if (auto* sp = dynamic_cast<const Sphere*>(s.get())) exact = 4 * pi / 3 * std::pow(sp->radius(), 3);
    if (auto* e = dynamic_cast<const Ellipsoid*>(s.get())) exact = 4 * pi / 3 * e->a() * e->b() * e->c();
    EXPECT_LT(v, exact) << spec;
    EXPECT_GT(v, 0.99 * exact) << spec;
  }
}

TEST(GenerateMesh, GridFaceCountsFollowTheResolution) {
  GenerateOptions o;
  o.resolution = 10;
  EXPECT_EQ(generate_mesh(Plane(1), o).triangles.size(), 200u);   // 10 x 10 quads
  EXPECT_EQ(generate_mesh(Torus(2, 1), o).triangles.size(), 100u);  // 10 x 5 quads
  // Cylinder r=1, h=2: 10 segments around (2 pi), round(10 * 2 / 2 pi) = 3 rows.
  EXPECT_EQ(generate_mesh(Cylinder(1, 2), o).triangles.size(), 60u);
  // A tall thin cylinder has its resolution along the height.
  const TriangleSoup tall = generate_mesh(Cylinder(0.1, 10), o);
  EXPECT_EQ(tall.triangles.size(), 2u * 10 * 3);  // 10 rows, max(3, round(0.63)) around
}

TEST(GenerateMesh, ResolutionOutOfRangeIsAUsageError) {
  for (const std::string& spec : kSpecs) {
    const auto s = parse_surface(spec);
    const std::vector<int> bad = is_icosphere(*s) ? std::vector<int>{-1, 11, 1000}
                                                  : std::vector<int>{-5, 0, 2, kMaxSegments + 1};
    for (int res : bad) {
      GenerateOptions o;
      o.resolution = res;
      EXPECT_THROW(generate_mesh(*s, o), UsageError) << spec << " " << res;
    }
  }
}

TEST(GenerateMesh, ConeApexIsOneVertexWithTheAngleSumOfAnInscribedPyramid) {
  for (const char* spec : {"cone", "cone:r=2,h=0.5", "cone:r=0.3,h=3"}) {
    const auto s = parse_surface(spec);
    const auto& cone = dynamic_cast<const Cone&>(*s);
    for (int res : {3, 16, 64}) {
      GenerateOptions o;
      o.resolution = res;
      const TriangleSoup m = generate_mesh(cone, o);
      std::size_t apex = 0;
      for (const Vec3& p : m.positions) apex += (p == cone.apex());
      EXPECT_EQ(apex, 1u);
      // The m faces around the apex meet a regular m-gon on the cone: each apex angle
      // is 2 asin((r / L) sin(pi / m)), below the smooth cone angle 2 pi r / L / m.
      const HalfedgeMesh mesh = HalfedgeMesh::build(m);
      const Index a = Index(m.positions.size() - 1);
      ASSERT_EQ(mesh.position(a), cone.apex());
      double angle_sum = 0;
      int fan = 0;
      mesh.for_each_outgoing(a, [&](Index h) {
        const Vec3 p = mesh.position(a);
        angle_sum += angle_between(mesh.position(mesh.head(h)) - p, mesh.position(mesh.tail(mesh.prev(h))) - p);
        ++fan;
      });
      const double k = cone.r() / cone.slant_length();
      EXPECT_NEAR(angle_sum, 2 * fan * std::asin(k * std::sin(pi / fan)), 1e-12) << spec << " " << res;
      EXPECT_LT(angle_sum, 2 * pi - cone.apex_angle_defect());
    }
  }
}

// --- the command ---------------------------------------------------------------------

TEST(CliGenerate, WritesTheMeshAndASummaryLine) {
  const auto dir = test::scratch_dir("generate");
  const auto out = (dir / "torus.obj").string();
  const auto r = test::run_cli({"generate", "torus:a=3,b=1", "--resolution", "12", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("vertices"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("faces"), std::string::npos) << r.err;
  const LoadedMesh m = load_mesh(out);
  GenerateOptions o;
  o.resolution = 12;
  const TriangleSoup direct = generate_mesh(Torus(3, 1), o);
  EXPECT_EQ(m.mesh.num_faces(), direct.triangles.size());
  EXPECT_EQ(m.mesh.num_vertices(), direct.positions.size());
  EXPECT_EQ(mesh_info(m.mesh).euler_characteristic, 0);
}

TEST(CliGenerate, IrregularIsReproducibleFromTheSeed) {
  const auto dir = test::scratch_dir("generate-seed");
  auto make = [&](const std::string& name, const std::string& seed) {
    const auto out = (dir / name).string();
    const auto r = test::run_cli({"generate", "sphere", "--resolution", "2", "--irregular", "--seed", seed, "-o", out});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(out, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = make("a.ply", "5"), b = make("b.ply", "5"), c = make("c.ply", "6");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(CliGenerate, BadRequestsGiveTheDocumentedExitCodes) {
  const auto dir = test::scratch_dir("generate-bad");
  const auto out = (dir / "x.obj").string();
  struct Case {
    std::vector<std::string> args;
    int code;
  };
  const std::vector<Case> cases = {
      {{"generate", "blob", "--resolution", "3", "-o", out}, 2},
      {{"generate", "sphere:R=-1", "--resolution", "3", "-o", out}, 2},
      {{"generate", "sphere", "--resolution", "11", "-o", out}, 2},
      {{"generate", "torus", "--resolution", "2", "-o", out}, 2},
      {{"generate", "torus", "--resolution", "abc", "-o", out}, 2},
      {{"generate", "torus", "-o", out}, 2},
      {{"generate", "torus", "--resolution", "8"}, 2},
      {{"generate", "torus", "--resolution", "8", "--irregular", "--seed", "-1", "-o", out}, 2},
      {{"generate", "torus", "--resolution", "8", "--irregular", "--seed", "x", "-o", out}, 2},
      {{"generate", "torus:a=1,b=1", "--resolution", "8", "-o", out}, 2},
      {{"generate", "torus", "--resolution", "8", "-o", (dir / "x.xyz").string()}, 2},
      {{"generate", "torus", "--resolution", "8", "-o", (dir / "no/such/dir/x.obj").string()}, 1},
  };
  for (const Case& c : cases) {
    const auto r = test::run_cli(c.args);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    EXPECT_EQ(r.exit_code, c.code) << line << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << line;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(BundledMeshes, AreOnTheirSurfacesWithTheRightTopology) {
  // meshes/*.obj made by tools/regen-meshes.sh (listed in meshes/README.md).
  const std::vector<std::pair<std::string, std::string>> bundled = {
      {"sphere.obj", "sphere"},           {"sphere-irregular.obj", "sphere"},
      {"torus.obj", "torus"},             {"torus-irregular.obj", "torus"},
      {"ellipsoid.obj", "ellipsoid"},     {"cylinder.obj", "cylinder"},
      {"cone.obj", "cone"},               {"saddle.obj", "saddle"},
      {"catenoid.obj", "catenoid"},       {"plane-irregular.obj", "plane"}};
  for (const auto& [file, spec] : bundled) {
    const auto path = test::bundled_meshes_dir() / file;
    if (!std::filesystem::exists(path)) {
      ADD_FAILURE() << "missing bundled mesh " << path;
      continue;
    }
    const auto s = parse_surface(spec);
    const LoadedMesh m = load_mesh(path);
    // OBJ stores 17 significant digits: positions round-trip exactly.
    for (const Vec3& p : m.mesh.positions()) ASSERT_LT(std::abs(s->distance(p)), on_surface_tolerance(*s)) << file;
    EXPECT_EQ(mesh_info(m.mesh).euler_characteristic, expected_topology(*s).chi) << file;
  }
}

}  // namespace
}  // namespace gg
