// Field models of docs/model.md section 4: flux conservation (closed meshes and with
// boundary), the P1 projection M k = mu, corner and interior values, the zero model.
#include <array>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "core/error.h"
#include "geometry/curvature.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr FieldModelKind kAll[] = {FieldModelKind::face, FieldModelKind::linear, FieldModelKind::vertex,
                                   FieldModelKind::galerkin};

HalfedgeMesh generated(const std::string& spec, int resolution, bool irregular, unsigned long long seed = 1) {
  auto surface = parse_surface(spec);
  return HalfedgeMesh::build(generate_mesh(*surface, {resolution, irregular, seed}));
}

struct NamedMesh {
  std::string name;
  HalfedgeMesh mesh;
};

std::vector<NamedMesh> test_meshes() {
  std::vector<NamedMesh> out;
  const std::vector<std::pair<std::string, int>> specs = {
      {"sphere:R=1", 3},        {"ellipsoid:a=1,b=1.5,c=2", 3}, {"torus:a=2,b=1", 24},
      {"cylinder:r=1,h=2", 16}, {"cone:r=1,h=2", 12},           {"saddle:c=1,size=1", 12},
      {"catenoid:c=1,h=1", 14}, {"plane:size=1", 10}};
  for (const auto& [spec, res] : specs)
    for (bool irregular : {false, true})
      out.push_back({spec + (irregular ? " irregular" : ""), generated(spec, res, irregular, 9)});
  for (const char* file : {"bob_small.ply", "spot.obj", "fertility.off", "camelhead.off", "bunny.ply"}) {
    const auto path = test::shared_meshes_dir() / file;
    if (test::shared_meshes_dir().empty()) break;
    try {
      out.push_back({file, load_mesh(path).mesh});
    } catch (const InputError&) {
    }
  }
  return out;
}

// The vertex measure the models must carry, computed here from compute_curvature
// (barycentric): Theta_v inside, K_v A_v (extrapolated K) on the boundary.
double expected_total_flux(const Curvature& c, double& scale) {
  long double sum = 0;
  scale = 0;
  for (std::size_t v = 0; v < c.angle_defect.size(); ++v) {
    const double mu = c.boundary[v] ? c.curvature_density[v] * c.vertex_area[v] : c.angle_defect[v];
    sum += mu;
    scale += std::abs(mu);
  }
  return double(sum);
}

TEST(FieldModel, TotalFluxEqualsTheVertexMeasure) {
  for (const auto& [name, mesh] : test_meshes()) {
    const Curvature c = compute_curvature(mesh);
    double scale = 0;
    const double expected = expected_total_flux(c, scale);
    bool closed = true;
    for (auto b : c.boundary) closed = closed && !b;
    for (FieldModelKind kind : kAll) {
      const FieldModel fm = FieldModel::build(mesh, kind);
      if (kind == FieldModelKind::vertex) {
        EXPECT_EQ(fm.total_flux(), 0.0) << name;
        continue;
      }
      // 1e-12 relative to sum |mu_v|: each flux is a product of rounded numbers (~1e-16
      // relative), the sums are compensated; galerkin adds the solve's residual.
      EXPECT_NEAR(fm.total_flux(), expected, 1e-12 * scale) << name << " " << to_string(kind);
      EXPECT_NEAR(fm.total_vertex_measure(), expected, 1e-13 * scale) << name;
      if (closed) {
        // On a closed mesh that is sum Theta_v = 2 pi chi.
        EXPECT_NEAR(fm.total_flux(), c.total.two_pi_chi, 1e-12 * scale + 1e-12) << name << " " << to_string(kind);
      }
    }
  }
}

TEST(FieldModel, WithBoundaryTheFluxIsNotTwoPiChiMinusTurning) {
  // State the identity that does hold with boundary, and that the naive one does not:
  // the extrapolated boundary measure is not the boundary turning.
  const HalfedgeMesh mesh = generated("saddle:c=1,size=1", 12, true, 4);
  const Curvature c = compute_curvature(mesh);
  const FieldModel fm = FieldModel::build(mesh, FieldModelKind::face);
  const double interior_only = c.total.sum_angle_defect;
  double boundary_part = 0;
  for (std::size_t v = 0; v < c.boundary.size(); ++v)
    if (c.boundary[v]) boundary_part += c.curvature_density[v] * c.vertex_area[v];
  EXPECT_NEAR(fm.total_flux(), interior_only + boundary_part, 1e-12 * (std::abs(interior_only) + std::abs(boundary_part)));
  EXPECT_GT(std::abs(boundary_part), 1e-3);  // the boundary really contributes
}

TEST(FieldModel, FaceFluxIsAreaTimesMeanOfCornerK) {
  const HalfedgeMesh mesh = generated("ellipsoid:a=1,b=1.5,c=2", 3, true, 2);
  const Curvature c = compute_curvature(mesh);
  const FieldModel face = FieldModel::build(mesh, FieldModelKind::face);
  const FieldModel linear = FieldModel::build(mesh, FieldModelKind::linear);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u01(0, 1);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    const double mean = (c.curvature_density[t[0]] + c.curvature_density[t[1]] + c.curvature_density[t[2]]) / 3;
    EXPECT_NEAR(face.flux(f), c.face_area[f] * mean, 1e-15 * std::abs(c.face_area[f] * mean) + 1e-300);
    EXPECT_NEAR(linear.flux(f), face.flux(f), 1e-15 * std::abs(face.flux(f)));
    // face: constant; linear: the corner K_v exactly at the corners, barycentric inside.
    const double b1 = u01(rng), b2 = (1 - b1) * u01(rng);
    EXPECT_NEAR(face.field_at(f, b1, b2), mean, 1e-15 * std::abs(mean));
    EXPECT_EQ(linear.field_at(f, 0, 0), c.curvature_density[t[0]]);
    EXPECT_EQ(linear.field_at(f, 1, 0), c.curvature_density[t[1]]);
    EXPECT_EQ(linear.field_at(f, 0, 1), c.curvature_density[t[2]]);
    const double b0 = 1 - b1 - b2;
    EXPECT_NEAR(linear.field_at(f, b1, b2),
                b0 * c.curvature_density[t[0]] + b1 * c.curvature_density[t[1]] + b2 * c.curvature_density[t[2]],
                1e-14 * std::abs(mean));
  }
  EXPECT_TRUE(face.constant_in_face());
  EXPECT_FALSE(linear.constant_in_face());
}

TEST(FieldModel, VertexModelIsZeroEverywhere) {
  const HalfedgeMesh mesh = generated("torus:a=2,b=1", 20, true, 5);
  const FieldModel fm = FieldModel::build(mesh, FieldModelKind::vertex);
  for (double x : fm.corner_values()) EXPECT_EQ(x, 0.0);
  for (double x : fm.face_flux()) EXPECT_EQ(x, 0.0);
  EXPECT_EQ(fm.field_at(3, 0.2, 0.3), 0.0);
  EXPECT_TRUE(fm.constant_in_face());
}

TEST(FieldModel, GalerkinSolvesTheMassMatrixSystem) {
  for (const auto& [name, mesh] : test_meshes()) {
    const FieldModel fm = FieldModel::build(mesh, FieldModelKind::galerkin);
    const auto mu = fm.vertex_measure();
    double scale = 0;
    for (double x : mu) scale = std::max(scale, std::abs(x));
    // Independent residual: M k from the explicit element formula, not Eigen's matrix.
    const std::vector<double> mk = apply_p1_mass_matrix(mesh, fm.vertex_values());
    double worst = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v) worst = std::max(worst, std::abs(mk[v] - mu[v]));
    // The P1 mass matrix is well conditioned (its condition number depends on the mesh
    // quality, not on h), so the LDLT residual is a few ulps of max |mu|.
    EXPECT_LT(worst, 1e-12 * scale) << name;
    EXPECT_LT(fm.galerkin_residual(), 1e-12 * scale) << name;
    // Corner values are the vertex k.
    for (Index f = 0; f < mesh.num_faces(); ++f)
      for (int i = 0; i < 3; ++i) EXPECT_EQ(fm.face_corners(f)[i], fm.vertex_values()[mesh.triangle(f)[i]]);
  }
}

// The face model stores one value per face (the piecewise-constant models do): what it
// reads back is what three stored corners gave, bit for bit. Checked against the linear
// model's corners, which are the vertex K_v: the face value is their mean, each of the
// three corners and corner_values() return it, face_mean is the mean of the three (the
// same rounding as before), and the flux is the area times that mean.
TEST(FieldModel, ConstantModelsReadThreeEqualCornersFromOneStoredValue) {
  for (const auto& [name, mesh] : test_meshes()) {
    const FieldModel face = FieldModel::build(mesh, FieldModelKind::face);
    const FieldModel linear = FieldModel::build(mesh, FieldModelKind::linear);
    const std::vector<double> all = face.corner_values(), all_linear = linear.corner_values();
    ASSERT_EQ(all.size(), 3 * std::size_t(mesh.num_faces())) << name;
    ASSERT_EQ(all_linear.size(), all.size()) << name;
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const std::array<double, 3> k = linear.face_corners(f), c = face.face_corners(f);
      const double b = (k[0] + k[1] + k[2]) / 3.0;
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(c[i], b) << name << " face " << f;
        EXPECT_EQ(all[3 * std::size_t(f) + i], b) << name << " face " << f;
        EXPECT_EQ(all_linear[3 * std::size_t(f) + i], k[i]) << name << " face " << f;
      }
      EXPECT_EQ(face.face_mean(f), (b + b + b) / 3.0) << name;
      EXPECT_EQ(face.field_at(f, 0.25, 0.5), b + 0.25 * (b - b) + 0.5 * (b - b)) << name;
    }
  }
}

TEST(FieldModel, MassMatrixRowsSumToBarycentricAreas) {
  // M 1 = A_v (barycentric): an identity of the element matrix, and the reason the
  // galerkin flux equals sum mu.
  const HalfedgeMesh mesh = generated("catenoid:c=1,h=1", 12, true, 6);
  const Curvature c = compute_curvature(mesh);
  const std::vector<double> ones(mesh.num_vertices(), 1.0);
  const auto m1 = apply_p1_mass_matrix(mesh, ones);
  for (Index v = 0; v < mesh.num_vertices(); ++v) EXPECT_NEAR(m1[v], c.vertex_area[v], 1e-15 * c.vertex_area[v] * 4);
}

TEST(FieldModel, GalerkinOnAFlatPatchIsZeroAndOnASphereNearOne) {
  const FieldModel flat = FieldModel::build(generated("plane:size=1", 10, true, 1), FieldModelKind::galerkin);
  for (double k : flat.vertex_values()) EXPECT_NEAR(k, 0.0, 1e-12);
  // Unit icosphere. At the 12 valence-5 vertices the barycentric K_v keeps an O(1) error
  // under refinement (pointwise non-convergence, docs/model.md section 8); the L2
  // projection of the vertex measure cannot cure a local O(1) error of the measure's
  // density, so its pointwise error does not converge either: at least half of it
  // survives each refinement, and it stays at least as large as the density's. Its
  // area-weighted mean is the total flux over the area, 4 pi / A -> 1 (an identity).
  double previous = 0;
  for (int level : {2, 3, 4}) {
    const HalfedgeMesh mesh = generated("sphere:R=1", level, false);
    const Curvature c = compute_curvature(mesh);
    const FieldModel g = FieldModel::build(mesh, FieldModelKind::galerkin);
    double kmax = 0, kv_max = 0, weighted = 0, area = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v) {
      kmax = std::max(kmax, std::abs(g.vertex_values()[v] - 1));
      kv_max = std::max(kv_max, std::abs(c.curvature_density[v] - 1));
      weighted += g.vertex_values()[v] * c.vertex_area[v];
      area += c.vertex_area[v];
    }
    EXPECT_GE(kmax, kv_max) << level;
    if (previous > 0) EXPECT_GT(kmax, 0.5 * previous) << level;
    previous = kmax;
    EXPECT_NEAR(weighted / area, 4 * std::acos(-1.0) / area, 1e-12);
  }
}

// FieldArrays::values keeps the values bit for bit and the totals, and nothing else: the
// arrays are empty, flux(f) refuses, for every model on every test mesh (and from_face_flux).
TEST(FieldModel, ValuesOnlyKeepsTheSameValuesAndTotals) {
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  auto expect_same_values = [&](const FieldModel& all, const FieldModel& lean, Index nf) {
    EXPECT_TRUE(all.keeps_all_arrays());
    EXPECT_FALSE(lean.keeps_all_arrays());
    for (Index f = 0; f < nf; ++f) {
      const auto a = all.face_corners(f), b = lean.face_corners(f);
      for (int i = 0; i < 3; ++i) ASSERT_EQ(bits(a[i]), bits(b[i])) << "face " << f;
      ASSERT_EQ(bits(all.face_mean(f)), bits(lean.face_mean(f))) << "face " << f;
    }
    EXPECT_EQ(bits(all.total_flux()), bits(lean.total_flux()));
    EXPECT_EQ(bits(all.total_vertex_measure()), bits(lean.total_vertex_measure()));
    EXPECT_EQ(bits(all.galerkin_residual()), bits(lean.galerkin_residual()));
    EXPECT_TRUE(lean.face_flux().empty());
    EXPECT_TRUE(lean.vertex_measure().empty());
    EXPECT_TRUE(lean.vertex_values().empty());
    if (nf > 0) EXPECT_THROW(lean.flux(0), std::logic_error);
  };
  for (const auto& m : test_meshes()) {
    SCOPED_TRACE(m.name);
    for (FieldModelKind kind : kAll) {
      SCOPED_TRACE(to_string(kind));
      expect_same_values(FieldModel::build(m.mesh, kind), FieldModel::build(m.mesh, kind, FieldArrays::values),
                         m.mesh.num_faces());
    }
    const FieldModel face = FieldModel::build(m.mesh, FieldModelKind::face);
    const std::vector<double> flux(face.face_flux().begin(), face.face_flux().end());
    expect_same_values(FieldModel::from_face_flux(m.mesh, FieldModelKind::jet, flux),
                       FieldModel::from_face_flux(m.mesh, FieldModelKind::jet, flux, FieldArrays::values),
                       m.mesh.num_faces());
  }
}

TEST(FieldModel, NamesParseAndUnknownIsAUsageError) {
  for (FieldModelKind k : kAll) EXPECT_EQ(parse_field_model_kind(to_string(k)), k);
  EXPECT_THROW(parse_field_model_kind("dipole"), UsageError);
  EXPECT_THROW(parse_field_model_kind(""), UsageError);
}

TEST(FieldModel, IsolatedVerticesAreHarmless) {
  TriangleSoup s = generate_mesh(*parse_surface("sphere:R=1"), {2, true, 3});
  s.positions.push_back({5, 5, 5});  // referenced by no face
  const HalfedgeMesh mesh = HalfedgeMesh::build(s);
  for (FieldModelKind kind : kAll) {
    const FieldModel fm = FieldModel::build(mesh, kind);
    EXPECT_EQ(fm.vertex_values().back(), 0.0);
    if (kind != FieldModelKind::vertex) EXPECT_NEAR(fm.total_flux(), 4 * std::acos(-1.0), 1e-12 * 4 * 3.2);
  }
}

}  // namespace
}  // namespace gg
