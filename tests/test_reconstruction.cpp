// Vertex jets and the reconstructed surface S_h (docs/model.md, "The reconstructed
// surface"): pointwise K of the jets against the exact K on regular and irregular meshes
// of analytic surfaces (orders of convergence, the valence-5 vertices of icospheres),
// S_h's own identities (continuity across edges, closest point, shape operator against a
// finite difference of its normal, Gauss-Bonnet of its patches), and the inputs with no
// well-posed jet.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/error.h"
#include "geometry/curvature.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "reconstruction/jets.h"
#include "reconstruction/reconstructed_surface.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr double kPi = std::numbers::pi;

HalfedgeMesh generated(const std::string& spec, int resolution, bool irregular, unsigned long long seed = 1) {
  auto surface = parse_surface(spec);
  return HalfedgeMesh::build(generate_mesh(*surface, {resolution, irregular, seed}));
}

struct JetError {
  double max = 0;          // max_v |K_jet - K(closest point of the vertex)|
  double max_valence5 = 0;  // the same over valence-5 vertices
  double max_H = 0;        // max |H_jet - H|
};

JetError jet_error(const HalfedgeMesh& mesh, const Surface& surface, int degree, JetFitter fitter = JetFitter::own) {
  const Jets jets = fit_vertex_jets(mesh, {degree, 1, fitter});
  JetError e;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    const VertexJet& j = jets.vertex[v];
    EXPECT_TRUE(j.valid);
    const Vec3 q = surface.closest_point(mesh.position(v));
    const double err = std::abs(j.gaussian_curvature() - surface.gaussian_curvature(q));
    e.max = std::max(e.max, err);
    int valence = 0;
    mesh.for_each_outgoing(v, [&](Index) { ++valence; });
    if (valence == 5) e.max_valence5 = std::max(e.max_valence5, err);
    // H = trace(S) / 2 of the exact surface.
    const Vec3 n = surface.normal(q);
    Vec3 t1 = std::abs(n.x) < 0.8 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    t1 = normalized(t1 - dot(t1, n) * n);
    const Vec3 t2 = cross(n, t1);
    const double H = 0.5 * (surface.second_fundamental_form(q, t1) + surface.second_fundamental_form(q, t2));
    e.max_H = std::max(e.max_H, std::abs(j.mean_curvature() - H));
  }
  return e;
}

double order(double e_coarse, double e_fine) { return std::log2(e_coarse / e_fine); }

// Acceptance of the jets (the numbers): on jittered tori with every vertex on the
// torus, max |K_jet - K| falls at order >= 1.8 from resolution 64 to 128, at degree 4 and
// at degree 3 (theory: O(h^(d-1)) pointwise, Cazals & Pouget 2005), while the angle
// defect's density does not converge there (tests/test_curvature.cpp).
TEST(Jets, PointwiseOrderOnJitteredTori) {
  auto torus = parse_surface("torus:a=2,b=1");
  for (const int degree : {3, 4}) {
    const JetError e64 = jet_error(generated("torus:a=2,b=1", 64, true, 7), *torus, degree);
    const JetError e128 = jet_error(generated("torus:a=2,b=1", 128, true, 7), *torus, degree);
    std::printf("torus jittered degree %d: max |dK| %.3e -> %.3e (order %.2f), max |dH| %.3e -> %.3e\n", degree,
                e64.max, e128.max, order(e64.max, e128.max), e64.max_H, e128.max_H);
    EXPECT_GE(order(e64.max, e128.max), 1.8) << "degree " << degree;
  }
  // The angle defect's density on the same meshes: no convergence (Borrelli et al. 2003).
  double defect[2];
  for (int k = 0; k < 2; ++k) {
    const HalfedgeMesh mesh = generated("torus:a=2,b=1", k ? 128 : 64, true, 7);
    defect[k] = compare_with_surface(mesh, compute_curvature(mesh), *torus).max;
  }
  std::printf("torus jittered angle defect: max |dK| %.3e -> %.3e (order %.2f)\n", defect[0], defect[1],
              order(defect[0], defect[1]));
  EXPECT_LT(order(defect[0], defect[1]), 0.5);
}

// The two fitters (ours in the vertex-normal frame, CGAL's in the PCA frame, on the same
// neighbourhoods) agree to within their own errors against the exact K, and converge at
// the same order, on a jittered torus and an irregular icosphere.
TEST(Jets, OwnFitterAgreesWithCgal) {
  struct Case {
    const char* spec;
    int coarse, fine;
  };
  for (const Case c : {Case{"torus:a=2,b=1", 32, 64}, Case{"sphere:R=1", 3, 4}}) {
    auto surface = parse_surface(c.spec);
    for (const int degree : {3, 4}) {
      double own[2], cgal[2];
      for (int k = 0; k < 2; ++k) {
        const HalfedgeMesh mesh = generated(c.spec, k ? c.fine : c.coarse, true, 2);
        own[k] = jet_error(mesh, *surface, degree).max;
        cgal[k] = jet_error(mesh, *surface, degree, JetFitter::cgal).max;
        const Jets a = fit_vertex_jets(mesh, {degree, 1, JetFitter::own});
        const Jets b = fit_vertex_jets(mesh, {degree, 1, JetFitter::cgal});
        double diff = 0;
        for (Index v = 0; v < mesh.num_vertices(); ++v)
          diff = std::max(diff, std::abs(a.vertex[v].gaussian_curvature() - b.vertex[v].gaussian_curvature()));
        std::printf("%s degree %d: max |K_own - K| %.3e, |K_cgal - K| %.3e, |K_own - K_cgal| %.3e\n", c.spec, degree,
                    own[k], cgal[k], diff);
        EXPECT_LT(diff, own[k] + cgal[k]) << c.spec << " degree " << degree;
      }
      EXPECT_NEAR(order(own[0], own[1]), order(cgal[0], cgal[1]), 0.7) << c.spec << " degree " << degree;
    }
  }
}

// At the 12 valence-5 vertices of icospheres (where the angle defect's density has an
// O(1) error) the jets' error falls at least 3x per level, regular and irregular.
TEST(Jets, ValenceFiveVerticesOfIcospheres) {
  auto sphere = parse_surface("sphere:R=1");
  for (const bool irregular : {false, true})
    for (const int degree : {3, 4}) {
      double prev = 0;
      for (int level = 3; level <= 6; ++level) {
        const JetError e = jet_error(generated("sphere:R=1", level, irregular, 3), *sphere, degree);
        std::printf("icosphere %s level %d degree %d: max |dK| %.3e, at valence 5 %.3e\n",
                    irregular ? "irregular" : "regular", level, degree, e.max, e.max_valence5);
        ASSERT_GT(e.max_valence5, 0);
        if (level > 3) EXPECT_GE(prev / e.max_valence5, 3.0) << "level " << level << " degree " << degree;
        prev = e.max_valence5;
      }
    }
}

// S_h of irregular icospheres, levels 3-5: the two faces' formulas agree at points of
// their shared edge (to rounding); the tangent plane's jump across an edge is of the
// order of S_h's own normal error; the closest point of a point of S_h is itself; the
// shape operator is the derivative of the normal (a central difference, step 1e-5:
// truncation ~1e-10, rounding ~1e-11); and the errors of S_h against the sphere fall at
// the orders a degree-4 jet gives (position h^5, normal h^4, K h^3; measured 5.7, 4.6,
// 3.2-3.7; asserted with a margin), as does the patches' total curvature - 4 pi
// (Gauss-Bonnet holds on S_h up to its kinks: measured order 4).
TEST(ReconstructedSurface, IdentitiesAndOrdersOnIrregularSpheres) {
  struct Level {
    double position = 0, normal = 0, K = 0, gauss_bonnet = 0;
  };
  std::vector<Level> levels;
  for (int level = 3; level <= 5; ++level) {
    const HalfedgeMesh mesh = generated("sphere:R=1", level, true, 5);
    const ReconstructedSurface S = ReconstructedSurface::build(mesh);
    Level L;
    double max_gap = 0, max_normal_jump = 0;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> U(0, 1);
    const double c[3][2] = {{0, 0}, {1, 0}, {0, 1}};
    for (Index h = 0; h < mesh.num_interior_halfedges(); h += 7) {
      const Index t = mesh.twin(h);
      const Index f = h / 3, g = t / 3;
      const int i = int(h % 3), j = int(t % 3);
      const double s = U(rng);
      // f runs from corner i to i+1; g from its corner j (= f's i+1) to j+1 (= f's i).
      const double bf1 = (1 - s) * c[i][0] + s * c[(i + 1) % 3][0], bf2 = (1 - s) * c[i][1] + s * c[(i + 1) % 3][1];
      const double bg1 = s * c[j][0] + (1 - s) * c[(j + 1) % 3][0], bg2 = s * c[j][1] + (1 - s) * c[(j + 1) % 3][1];
      const PatchPoint pf = S.evaluate(f, bf1, bf2), pg = S.evaluate(g, bg1, bg2);
      max_gap = std::max(max_gap, norm(pf.X - pg.X));
      max_normal_jump = std::max(max_normal_jump, norm(pf.N - pg.N));
    }
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      double b1 = U(rng), b2 = U(rng);
      if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
      const PatchPoint P = S.evaluate(f, b1, b2);
      L.position = std::max(L.position, std::abs(norm(P.X) - 1));
      L.K = std::max(L.K, std::abs(P.K - 1));
      L.normal = std::max(L.normal, norm(P.N - normalized(P.X)));
    }
    double max_self = 0;
    for (Index f = 0; f < mesh.num_faces(); f += 13) {
      const PatchPoint P = S.evaluate(f, 0.2, 0.3);
      for (const double d : {0.0, 1e-3, -1e-3}) max_self = std::max(max_self, norm(S.closest_point(P.X + d * P.N) - P.X));
    }
    double max_S = 0;
    for (Index f = 0; f < mesh.num_faces(); f += 17) {
      const PatchPoint P = S.evaluate(f, 0.3, 0.4);
      const Vec3 q = S.closest_point(P.X);
      const Vec3 w = normalized(P.X1);
      const Vec3 Sw = S.shape_operator(q, w);
      // The chart velocity of the curve through q with velocity w: G^-1 X^T w.
      const double G11 = dot(P.X1, P.X1), G12 = dot(P.X1, P.X2), G22 = dot(P.X2, P.X2), det = G11 * G22 - G12 * G12;
      const double r1 = dot(w, P.X1), r2 = dot(w, P.X2);
      const double c1 = (G22 * r1 - G12 * r2) / det, c2 = (G11 * r2 - G12 * r1) / det;
      const double eps = 1e-5;
      const Vec3 dN =
          (S.evaluate(f, 0.3 + eps * c1, 0.4 + eps * c2).N - S.evaluate(f, 0.3 - eps * c1, 0.4 - eps * c2).N) / (2 * eps);
      max_S = std::max(max_S, norm(dN - Sw));
    }
    double total = 0;
    for (Index f = 0; f < mesh.num_faces(); ++f) total += S.face_total_curvature(f, 1);
    L.gauss_bonnet = std::abs(total - 4 * kPi);
    std::printf("level %d: edge gap %.2e, normal jump %.2e | position %.2e, normal %.2e, K %.2e, "
                "Gauss-Bonnet %.2e | closest point %.2e, shape operator %.2e\n",
                level, max_gap, max_normal_jump, L.position, L.normal, L.K, L.gauss_bonnet, max_self, max_S);
    EXPECT_LT(max_gap, 1e-14) << level;
    EXPECT_LT(max_normal_jump, 2 * L.normal) << level;
    EXPECT_LT(max_self, 1e-12) << level;
    EXPECT_LT(max_S, 1e-8) << level;
    levels.push_back(L);
  }
  for (std::size_t k = 1; k < levels.size(); ++k) {
    EXPECT_GE(order(levels[k - 1].position, levels[k].position), 4.5) << k;
    EXPECT_GE(order(levels[k - 1].normal, levels[k].normal), 3.5) << k;
    EXPECT_GE(order(levels[k - 1].K, levels[k].K), 2.8) << k;
    EXPECT_GE(order(levels[k - 1].gauss_bonnet, levels[k].gauss_bonnet), 3.0) << k;
  }
}

// No well-posed jet: a lone triangle (3 points), a tetrahedron (4 points), a fan of
// needles (all points nearly on a line).
TEST(Jets, InputsWithoutAWellPosedJetNameTheVertex) {
  auto expect_refused = [](TriangleSoup soup, const std::string& what) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(std::move(soup));
    try {
      fit_vertex_jets(mesh);
      ADD_FAILURE() << what << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("vertex "), std::string::npos) << what << ": " << e.what();
      std::printf("%s: %s\n", what.c_str(), e.what());
    }
  };
  expect_refused({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}}, "lone triangle");
  expect_refused({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}},
                 "tetrahedron");
  {
    // A fan of 8 needles round vertex 0: every point within 1e-9 of the x-axis.
    TriangleSoup s;
    s.positions.push_back({0, 0, 0});
    const int n = 8;
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * k / n;
      s.positions.push_back({1.0 + 0.1 * k, 1e-9 * std::cos(a), 1e-9 * std::sin(a)});
    }
    for (int k = 0; k < n; ++k) s.triangles.push_back({0, Index(1 + k), Index(1 + (k + 1) % n)});
    expect_refused(std::move(s), "needle fan");
  }
}

// Every shared mesh that loads gets jets without a NaN, and its reconstruction is finite
// at every face centroid; the triangle soup (100 lone triangles, 3 points per component)
// is refused naming a vertex. Scans have noisy jets (|K| up to ~1e7 on horse.ply): that
// is the data's, not a NaN.
TEST(Jets, EverySharedMeshThatLoads) {
  GG_REQUIRE_SHARED_MESHES();
  int fitted = 0;
  for (const auto& path : test::shared_mesh_files()) {
    LoadedMesh m;
    try {
      m = load_mesh(path);
    } catch (const InputError&) {
      continue;  // refused without --repair (tests/test_cli_shared_meshes.cpp)
    }
    const std::string name = path.filename().string();
    if (name == "soup.stl") {
      EXPECT_THROW(fit_vertex_jets(m.mesh), InputError) << name;
      continue;
    }
    SCOPED_TRACE(name);
    const Jets jets = fit_vertex_jets(m.mesh);
    for (Index v = 0; v < m.mesh.num_vertices(); ++v) {
      const VertexJet& j = jets.vertex[v];
      EXPECT_EQ(j.valid, !m.mesh.is_isolated_vertex(v)) << v;
      if (!j.valid) continue;
      ASSERT_TRUE(std::isfinite(j.k1) && std::isfinite(j.k2) && is_finite(j.normal) && is_finite(j.origin) &&
                  is_finite(j.dir1))
          << "vertex " << v;
      ASSERT_NEAR(norm(j.normal), 1.0, 1e-12) << v;
    }
    const ReconstructedSurface S(m.mesh, jets);
    for (Index f = 0; f < m.mesh.num_faces(); ++f) {
      const PatchPoint P = S.evaluate(f, 1.0 / 3, 1.0 / 3);
      ASSERT_TRUE(is_finite(P.X) && is_finite(P.N) && std::isfinite(P.K)) << "face " << f;
    }
    std::printf("%s: %u vertices, %u fallbacks, %u without the normal test, up to %d rings\n", name.c_str(),
                unsigned(m.mesh.num_vertices()), unsigned(jets.fallbacks), unsigned(jets.unchecked_normals),
                jets.max_rings);
    ++fitted;
  }
  EXPECT_GE(fitted, 9);
}

}  // namespace
}  // namespace gg
