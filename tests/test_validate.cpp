// validate(): each defect on a hand-made soup (count and first element), random
// injections of k defects into clean closed meshes (counts exactly k), and the expected
// findings of every mesh in ../shared/meshes (README.md there).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "io/import.h"
#include "mesh/edge_table.h"
#include "mesh/validate.h"
#include "mesh/weld.h"
#include "support/defect_soups.h"
#include "support/test_support.h"

namespace gg {
namespace {

using test::append;
using test::cube;
using test::icosahedron;
using test::subdivided_sphere;
using test::tetrahedron;

// The findings as {defect: count}, for compact comparisons.
std::map<Defect, std::size_t> counts(const ValidationReport& r) {
  std::map<Defect, std::size_t> m;
  for (const Finding& f : r.findings) m[f.defect] = f.count;
  return m;
}

void expect_order(const ValidationReport& r) {
  for (std::size_t i = 1; i < r.findings.size(); ++i)
    EXPECT_LT(int(r.findings[i - 1].defect), int(r.findings[i].defect));
}

TEST(Validate, CleanClosedMeshesHaveNoFinding) {
  for (const TriangleSoup& s : {tetrahedron(), cube(), icosahedron(), subdivided_sphere(3), test::grid(5, 4)}) {
    const ValidationReport r = validate(s);
    EXPECT_TRUE(r.findings.empty()) << r.findings.front().describe();
    EXPECT_TRUE(r.usable());
    EXPECT_EQ(r.refusal(), "");
  }
}

TEST(Validate, EmptySoups) {
  EXPECT_TRUE(validate(TriangleSoup{}).findings.empty());
  const ValidationReport r = validate(TriangleSoup{{{0, 0, 0}, {1, 0, 0}}, {}});
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::UnreferencedVertex, 2}}));
  EXPECT_EQ(r.findings[0].first, "vertex 0");
}

TEST(Validate, TetrahedronWithOneFlippedFace) {
  TriangleSoup s = tetrahedron();
  test::flip(s.triangles[2]);  // (0, 3, 2): now disagrees with its three neighbours
  const ValidationReport r = validate(s);
  ASSERT_EQ(r.findings.size(), 1u);
  const Finding& f = r.findings[0];
  EXPECT_EQ(f.defect, Defect::InconsistentOrientation);
  EXPECT_EQ(f.count, 3u);
  // The first corner in file order on such an edge: face 0, edge 2-0 (corner 2).
  EXPECT_EQ(f.first, "vertices 0-2, faces 0 and 2");
  EXPECT_TRUE(f.fatal);
  EXPECT_TRUE(f.repairable);
  EXPECT_EQ(r.refusal(), "3 inconsistently oriented edges (first: vertices 0-2, faces 0 and 2); rerun with --repair");
}

TEST(Validate, TwoTetrahedraSharingAVertexIsABowTie) {
  TriangleSoup s = tetrahedron();
  TriangleSoup b = tetrahedron();
  // The copy's vertex 0 (index 4) lands on vertex 1 of the first, (1,-1,-1); glue it.
  append(s, b, {0, -2, -2});
  for (Triangle& t : s.triangles)
    for (Index& v : t)
      if (v == 4) v = 1;
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::UnreferencedVertex, 1}, {Defect::NonManifoldVertex, 1}}));
  EXPECT_EQ(r.find(Defect::NonManifoldVertex)->first, "vertex 1, 2 fans");
  EXPECT_EQ(r.find(Defect::UnreferencedVertex)->first, "vertex 4");
  EXPECT_FALSE(r.find(Defect::UnreferencedVertex)->fatal);
  EXPECT_EQ(r.find(Defect::NonManifoldVertex)->describe(), "1 non-manifold vertex (first: vertex 1, 2 fans)");
  EXPECT_EQ(r.refusal(), "1 non-manifold vertex (first: vertex 1, 2 fans); rerun with --repair");
}

TEST(Validate, ThreeTrianglesOnOneEdge) {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  s.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::NonManifoldEdge, 1}}));
  EXPECT_EQ(r.findings[0].first, "vertices 0-1, 3 faces");
  EXPECT_EQ(r.findings[0].describe(), "1 non-manifold edge (first: vertices 0-1, 3 faces)");
}

TEST(Validate, DuplicatedFaceInAnyOrderOrOrientation) {
  // Face 5 of the icosahedron is (1, 5, 9); append it again in each of the 6 orders.
  Triangle t{1, 5, 9};
  std::sort(t.begin(), t.end());
  int orders = 0;
  do {
    TriangleSoup s = icosahedron();
    s.triangles.push_back(t);
    const ValidationReport r = validate(s);
    const Finding* d = r.find(Defect::DuplicateFace);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->count, 1u);
    EXPECT_EQ(d->first, "face 20, same vertices as face 5");
    // The three edges of face 5 now carry three faces each; nothing else is wrong.
    EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::DuplicateFace, 1}, {Defect::NonManifoldEdge, 3}}));
    ++orders;
  } while (std::next_permutation(t.begin(), t.end()));
  EXPECT_EQ(orders, 6);
}

TEST(Validate, ZeroAreaFaceWithExactlyCollinearCorners) {
  TriangleSoup s = test::grid(2, 2);
  const Index a = Index(s.positions.size());
  // Exactly collinear: c = a + 3 (b - a), all dyadic rationals, so exact in binary.
  s.positions.push_back({0.125, 5.5, 1.0});
  s.positions.push_back({0.375, 5.25, 1.5});
  s.positions.push_back({0.875, 4.75, 2.5});
  s.triangles.push_back({a, a + 1, a + 2});
  // Not collinear, though thinner than any tolerance would allow: 1e-100 off the line
  // (area 1e-100: its square, which every area computation forms, is still a double).
  s.positions.push_back({-1, 0, 20});
  s.positions.push_back({1, 0, 20});
  s.positions.push_back({0, 1e-100, 20});
  s.triangles.push_back({a + 3, a + 4, a + 5});
  // Coincident corners (distinct indices) also have zero area.
  s.positions.push_back({7, 7, 7});
  s.positions.push_back({7, 7, 7});
  s.positions.push_back({8, 7, 7});
  s.triangles.push_back({a + 6, a + 7, a + 8});
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::ZeroAreaFace, 2}}));
  EXPECT_EQ(r.findings[0].first, "face 8");
  EXPECT_EQ(r.findings[0].describe(), "2 zero-area faces (first: face 8)");
}

TEST(Validate, InwardClosedCube) {
  TriangleSoup s = cube();
  append(s, cube(), {3, 0, 0});
  for (std::size_t f = 12; f < 24; ++f) test::flip(s.triangles[f]);
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::InwardOrientation, 1}}));
  EXPECT_EQ(r.findings[0].first, "the component of face 12, 12 faces");
  EXPECT_EQ(r.findings[0].describe(), "1 inward-oriented closed component (first: the component of face 12, 12 faces)");
  // A warning: the paths do not depend on the orientation (docs/model.md section 1).
  EXPECT_FALSE(r.findings[0].fatal);
  EXPECT_TRUE(r.findings[0].repairable);
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(r.refusal(), "");
  // Far from the origin, the signed volume is still right (computed about a mesh vertex).
  TriangleSoup far = cube();
  for (Vec3& p : far.positions) p += Vec3{1e9, -1e9, 1e9};
  EXPECT_TRUE(validate(far).findings.empty());
}

TEST(Validate, UnreferencedVertexIsAWarning) {
  TriangleSoup s = icosahedron();
  s.positions.push_back({5, 5, 5});
  s.positions.push_back({6, 5, 5});
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::UnreferencedVertex, 2}}));
  EXPECT_FALSE(r.findings[0].fatal);
  EXPECT_TRUE(r.usable());
  EXPECT_EQ(r.refusal(), "");
  EXPECT_EQ(r.findings[0].describe(), "2 unreferenced vertices (first: vertex 12)");
}

TEST(Validate, NonFiniteCoordinatesAreFatalAndNotRepairable) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  TriangleSoup s = icosahedron();
  s.positions[7].y = inf;
  s.positions[3].z = nan;
  s.positions[9].x = -inf;
  const ValidationReport r = validate(s);
  const Finding* f = r.find(Defect::NonFiniteCoordinate);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, 3u);
  EXPECT_EQ(f->first, "vertex 3");
  EXPECT_FALSE(f->repairable);
  EXPECT_FALSE(r.usable());
  EXPECT_EQ(r.findings[0].defect, Defect::NonFiniteCoordinate);
  // No repair hint when something is not repairable.
  EXPECT_EQ(r.refusal().find("--repair"), std::string::npos) << r.refusal();
  EXPECT_EQ(r.refusal().rfind("3 vertices with non-finite coordinates (first: vertex 3)", 0), 0u) << r.refusal();
}

// Coordinates so large that edge products overflow are refused like NaN; scaled
// meshes just inside the range, and far below 1, stay valid (the geometry is exact
// under power-of-two scaling as long as nothing overflows or underflows).
TEST(Validate, CoordinatesBeyondTheDoubleRangeOfGeometryAreFatal) {
  for (double big : {1e151, -3e200, 1.7e308}) {
    TriangleSoup s = icosahedron();
    s.positions[5].y = big;
    const ValidationReport r = validate(s);
    // (Geometric findings such as the orientation of the now huge component may come
    // too; they are beside the point.)
    const Finding* f = r.find(Defect::CoordinateOutOfRange);
    ASSERT_NE(f, nullptr) << big;
    EXPECT_EQ(f->count, 1u);
    EXPECT_EQ(f->first, "vertex 5");
    EXPECT_FALSE(r.usable());
    EXPECT_EQ(r.refusal().find("--repair"), std::string::npos) << r.refusal();
    EXPECT_NE(r.refusal().find("1e150"), std::string::npos) << r.refusal();
  }
  for (double scale : {std::ldexp(1.0, 490), std::ldexp(1.0, -200)}) {
    TriangleSoup s = icosahedron();
    for (auto& p : s.positions) p *= scale;
    EXPECT_TRUE(validate(s).findings.empty()) << scale;
  }
}

// A face whose area underflows to exactly zero in double precision is zero-area even
// if its corners are not exactly collinear: nothing could divide by its area.
TEST(Validate, AreaUnderflowCountsAsZeroArea) {
  TriangleSoup s = icosahedron();
  for (auto& p : s.positions) p *= 1e-90;
  const ValidationReport r = validate(s);
  const Finding* f = r.find(Defect::ZeroAreaFace);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->count, s.triangles.size());
}

TEST(Validate, IndexOutOfRangeIsFatalAndNotRepairable) {
  TriangleSoup s = icosahedron();
  s.triangles[4][1] = 12;
  s.triangles[17][2] = 4000000000u;
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::IndexOutOfRange, 2}}));
  EXPECT_EQ(r.findings[0].first, "face 4, index 12 of 12 vertices");
  EXPECT_EQ(r.refusal(), "2 faces with out-of-range vertex indices (first: face 4, index 12 of 12 vertices)");
}

TEST(Validate, RepeatedVertexFace) {
  TriangleSoup s = icosahedron();
  s.triangles.push_back({3, 3, 9});
  s.triangles.push_back({2, 2, 2});
  const ValidationReport r = validate(s);
  EXPECT_EQ(counts(r), (std::map<Defect, std::size_t>{{Defect::RepeatedVertex, 2}}));
  EXPECT_EQ(r.findings[0].first, "face 20");
  EXPECT_EQ(r.findings[0].describe(), "2 faces with a repeated vertex (first: face 20)");
}

TEST(Validate, SingularAndPluralOfEveryDefect) {
  for (int d = 0; d <= int(Defect::InwardOrientation); ++d) {
    Finding one{Defect(d), 1, "", true, true};
    Finding many{Defect(d), 3, "", true, true};
    const std::string a = one.describe(), b = many.describe();
    EXPECT_EQ(a.rfind("1 ", 0), 0u);
    EXPECT_EQ(b.rfind("3 ", 0), 0u);
    EXPECT_NE(a.substr(2), b.substr(2)) << a;
    EXPECT_STRNE(defect_key(Defect(d)), "unknown");
  }
  EXPECT_EQ((Finding{Defect::NonManifoldEdge, 3, "vertices 17-42"}).describe(),
            "3 non-manifold edges (first: vertices 17-42)");
}

// --- random injections into clean closed meshes -----------------------------------------

class Injected : public ::testing::TestWithParam<int> {};

// k = 1..6 defects of each kind into a subdivided sphere (320 faces), 8 seeds.
TEST_P(Injected, CountsAreExact) {
  std::mt19937 rng(1234 + GetParam());
  const TriangleSoup base = subdivided_sphere(2);
  for (std::size_t k = 1; k <= 6; ++k) {
    for (const test::InjectedSoup& x : test::injected_soups(base, k, rng)) {
      SCOPED_TRACE(x.kind + ", seed " + std::to_string(GetParam()) + ", k = " + std::to_string(k));
      const ValidationReport r = validate(x.soup);
      EXPECT_EQ(counts(r), x.expected);
      expect_order(r);
      const Finding* f = r.find(x.checked);
      ASSERT_NE(f, nullptr);
      EXPECT_EQ(f->first.rfind(x.first, 0), 0u) << f->first << " vs " << x.first;
      bool any_fatal = false;
      for (const auto& [d, n] : x.expected)
        any_fatal = any_fatal || (d != Defect::UnreferencedVertex && d != Defect::InwardOrientation);
      EXPECT_EQ(r.usable(), !any_fatal);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, Injected, ::testing::Range(0, 8));

// --- every shared mesh --------------------------------------------------------------------

TriangleSoup load_welded(const std::filesystem::path& p) {
  TriangleSoup s = import_mesh(p).soup;
  weld_vertices(s, 0);
  return s;
}

// Expected findings after exact welding (../shared/meshes/README.md). Files not listed
// must have no finding at all. See the comments for numbers that differ from the README.
const std::map<std::string, std::map<Defect, std::size_t>>& expected_findings() {
  static const std::map<std::string, std::map<Defect, std::size_t>> m = {
      {"cow.obj", {{Defect::NonManifoldVertex, 1}}},
      {"beetle.obj", {{Defect::NonManifoldEdge, 47}}},
      {"bunny-trimesh.ply", {{Defect::DuplicateFace, 87}, {Defect::UnreferencedVertex, 25}, {Defect::NonManifoldEdge, 150}}},
      {"bunny.ply", {{Defect::UnreferencedVertex, 1113}}},
      // README: 3 non-manifold vertices, but that is the unwelded file (see
      // OgreUnweldedHasTheReadmesThreePinchedVertices): exact welding of its 9 duplicate
      // positions joins those fans. An independent script (fan walk by shared edges,
      // Python) agrees: 3 before welding (vertices 41706, 46750, 46754), 0 after.
      {"ogre.obj", {{Defect::ZeroAreaFace, 4}}},
      // Not in the README's table (it has no column for them): after welding the 102
      // repeated positions, 4 vertices (50, 57, 63, 70) join two fans each; the same
      // independent script agrees.
      {"two-boxes-bad-self-union.ply", {{Defect::NonManifoldVertex, 4}}},
      // README: "oriented", i.e. consistently; but inward: the signed volume is
      // -2.63e-4 (bounding box 0.084 wide, so not rounding noise; the same in the
      // independent script). Its stored vertex normals agree with the winding for
      // 96,958 of 96,966 faces, so they point inward too. A warning only: usable.
      // (The brief called horse clean; by this definition it is not, so it is listed.)
      {"horse.ply", {{Defect::InwardOrientation, 1}}},
  };
  return m;
}

TEST(ValidateSharedMeshes, ExpectedFindings) {
  GG_REQUIRE_SHARED_MESHES();
  for (const auto& p : test::shared_mesh_files()) {
    SCOPED_TRACE(p.filename().string());
    const ValidationReport r = validate(load_welded(p));
    expect_order(r);
    const auto it = expected_findings().find(p.filename().string());
    const std::map<Defect, std::size_t> want = it == expected_findings().end() ? std::map<Defect, std::size_t>{} : it->second;
    EXPECT_EQ(counts(r), want);
    for (const Finding& f : r.findings) std::cout << "  " << p.filename().string() << ": " << f.describe() << "\n";
  }
}

TEST(ValidateSharedMeshes, CowPinchedVertexIsTheOneTheReadmeNames) {
  GG_REQUIRE_SHARED_MESHES();
  const ValidationReport r = validate(load_welded(test::shared_meshes_dir() / "cow.obj"));
  ASSERT_NE(r.find(Defect::NonManifoldVertex), nullptr);
  // README: vertex #254 (1-based), with two fans of 6 and 4 faces.
  EXPECT_EQ(r.find(Defect::NonManifoldVertex)->first, "vertex 253, 2 fans");
}

TEST(ValidateSharedMeshes, OgreUnweldedHasTheReadmesThreePinchedVertices) {
  GG_REQUIRE_SHARED_MESHES();
  const ValidationReport r = validate(import_mesh(test::shared_meshes_dir() / "ogre.obj").soup);
  ASSERT_NE(r.find(Defect::NonManifoldVertex), nullptr);
  EXPECT_EQ(r.find(Defect::NonManifoldVertex)->count, 3u);
  EXPECT_EQ(r.find(Defect::NonManifoldVertex)->first, "vertex 41706, 2 fans");
  ASSERT_NE(r.find(Defect::ZeroAreaFace), nullptr);
  EXPECT_EQ(r.find(Defect::ZeroAreaFace)->count, 4u);
}

}  // namespace
}  // namespace gg
