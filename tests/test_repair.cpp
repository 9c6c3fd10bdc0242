// repair(): each defect on a hand-made soup (the report, and a result that validates
// clean and builds), random injections (every repaired soup valid and buildable, the
// report exact), and every mesh in ../shared/meshes. Kept vertices never move: every
// face of the result has the corner positions of a face of the input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <set>

#include "core/error.h"
#include "io/import.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/repair.h"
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
using Changes = std::vector<std::string>;

std::string all_findings(const ValidationReport& r) {
  std::string s;
  for (const Finding& f : r.findings) s += f.describe() + "; ";
  return s;
}

// The position triple of a face, in a canonical rotation (orientation kept).
using Corners = std::array<std::array<double, 3>, 3>;
Corners corners(const TriangleSoup& s, const Triangle& t) {
  Corners c;
  for (int i = 0; i < 3; ++i) c[i] = {s.positions[t[i]].x, s.positions[t[i]].y, s.positions[t[i]].z};
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}
Corners reversed(Corners c) {
  std::swap(c[1], c[2]);
  std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
  return c;
}

// The repaired soup is valid (no finding at all), builds, and each of its faces is a
// face of the input with the same corner positions (either orientation).
void expect_repaired(const TriangleSoup& input, const TriangleSoup& out) {
  const ValidationReport r = validate(out);
  EXPECT_TRUE(r.findings.empty()) << all_findings(r);
  EXPECT_NO_THROW(HalfedgeMesh::build(out));
  std::set<Corners> faces;
  for (const Triangle& t : input.triangles) {
    bool in_range = true;
    for (Index v : t) in_range = in_range && v < input.positions.size();
    if (in_range) faces.insert(corners(input, t));
  }
  std::size_t foreign = 0;
  for (const Triangle& t : out.triangles) {
    const Corners c = corners(out, t);
    if (!faces.count(c) && !faces.count(reversed(c))) ++foreign;
  }
  EXPECT_EQ(foreign, 0u);
  // Repair is idempotent: a second pass finds nothing to do.
  TriangleSoup again = out;
  EXPECT_EQ(repair(again).changes, std::vector<std::string>{});
  EXPECT_EQ(again.triangles, out.triangles);
  EXPECT_EQ(again.positions, out.positions);
}

Changes repaired(TriangleSoup& s) { return repair(s).changes; }

// Same faces up to rotation of each.
bool same_faces(const TriangleSoup& a, const TriangleSoup& b) {
  if (a.triangles.size() != b.triangles.size() || a.positions != b.positions) return false;
  for (std::size_t f = 0; f < a.triangles.size(); ++f) {
    Triangle x = a.triangles[f], y = b.triangles[f];
    std::rotate(x.begin(), std::min_element(x.begin(), x.end()), x.end());
    std::rotate(y.begin(), std::min_element(y.begin(), y.end()), y.end());
    if (x != y) return false;
  }
  return true;
}

TEST(Repair, CleanMeshesAreLeftAlone) {
  for (const TriangleSoup& s0 : {tetrahedron(), cube(), icosahedron(), subdivided_sphere(3), test::grid(4, 3)}) {
    TriangleSoup s = s0;
    EXPECT_EQ(repaired(s), Changes{});
    EXPECT_EQ(s.positions, s0.positions);
    EXPECT_EQ(s.triangles, s0.triangles);
  }
}

TEST(Repair, TetrahedronWithOneFlippedFaceIsTurnedBack) {
  // Whichever face is the flipped one, the majority wins: one face reoriented, and
  // the result is the original tetrahedron.
  for (std::size_t f = 0; f < 4; ++f) {
    TriangleSoup s = tetrahedron();
    test::flip(s.triangles[f]);
    const TriangleSoup input = s;
    EXPECT_EQ(repaired(s), Changes{"reoriented 1 face"}) << "flipped face " << f;
    EXPECT_TRUE(same_faces(s, tetrahedron()));
    expect_repaired(input, s);
  }
}

TEST(Repair, BowTieIsSplit) {
  TriangleSoup s = tetrahedron();
  append(s, tetrahedron(), {0, -2, -2});
  for (Triangle& t : s.triangles)
    for (Index& v : t)
      if (v == 4) v = 1;
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), (Changes{"split 1 non-manifold vertex into 2", "removed 1 unreferenced vertex"}));
  EXPECT_EQ(s.positions.size(), 8u);
  expect_repaired(input, s);
  // The copy of vertex 1 sits where vertex 1 is.
  EXPECT_EQ(s.positions.back(), s.positions[1]);
}

TEST(Repair, ThreeTrianglesOnOneEdgeAreCutApart) {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  s.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), (Changes{"cut 1 non-manifold edge apart", "split 2 non-manifold vertices into 6"}));
  EXPECT_EQ(s.positions.size(), 9u);
  expect_repaired(input, s);
}

TEST(Repair, DuplicatedFaceIsRemoved) {
  TriangleSoup s = icosahedron();
  s.triangles.push_back({9, 5, 1});  // face 5 reversed
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), Changes{"removed 1 duplicate face"});
  EXPECT_EQ(s.triangles, icosahedron().triangles);
  expect_repaired(input, s);
}

TEST(Repair, ZeroAreaFacesAreRemovedAndNearlyFlatOnesKept) {
  TriangleSoup s = test::grid(2, 2);
  const Index a = Index(s.positions.size());
  s.positions.push_back({0.125, 5.5, 1.0});
  s.positions.push_back({0.375, 5.25, 1.5});
  s.positions.push_back({0.875, 4.75, 2.5});
  s.triangles.push_back({a, a + 1, a + 2});
  s.positions.push_back({-1, 0, 20});
  s.positions.push_back({1, 0, 20});
  s.positions.push_back({0, 1e-100, 20});
  s.triangles.push_back({a + 3, a + 4, a + 5});
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), (Changes{"removed 1 zero-area face", "removed 3 unreferenced vertices"}));
  EXPECT_EQ(s.triangles.size(), 9u);
  expect_repaired(input, s);
}

TEST(Repair, InwardCubeIsFlipped) {
  TriangleSoup s = cube();
  append(s, cube(), {3, 0, 0});
  for (std::size_t f = 12; f < 24; ++f) test::flip(s.triangles[f]);
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), Changes{"flipped 1 inward component (12 faces)"});
  TriangleSoup want = cube();
  append(want, cube(), {3, 0, 0});
  EXPECT_TRUE(same_faces(s, want));
  expect_repaired(input, s);
}

TEST(Repair, OpenComponentKeepsTheMajorityOrientation) {
  TriangleSoup s = test::grid(3, 3);  // 18 faces
  for (std::size_t f : {2, 7, 11}) test::flip(s.triangles[f]);
  for (Triangle& t : s.triangles) test::flip(t);  // now 15 of 18 face -z
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), Changes{"reoriented 3 faces"});
  for (const Triangle& t : s.triangles) {
    const Vec3 n = cross(s.positions[t[1]] - s.positions[t[0]], s.positions[t[2]] - s.positions[t[0]]);
    EXPECT_LT(n.z, 0);
  }
  expect_repaired(input, s);
}

TEST(Repair, UnreferencedVerticesAreDroppedWithoutMovingTheOthers) {
  TriangleSoup s = icosahedron();
  s.positions.insert(s.positions.begin() + 3, Vec3{5, 5, 5});
  for (Triangle& t : s.triangles)
    for (Index& v : t)
      if (v >= 3) ++v;
  s.positions.push_back({6, 5, 5});
  const TriangleSoup input = s;
  EXPECT_EQ(repaired(s), Changes{"removed 2 unreferenced vertices"});
  EXPECT_EQ(s.positions, icosahedron().positions);
  EXPECT_EQ(s.triangles, icosahedron().triangles);
  expect_repaired(input, s);
}

TEST(Repair, RepeatedVertexFacesAreRemoved) {
  TriangleSoup s = icosahedron();
  s.triangles.insert(s.triangles.begin() + 4, Triangle{3, 3, 9});
  s.triangles.push_back({2, 2, 2});
  EXPECT_EQ(repaired(s), Changes{"removed 2 faces with a repeated vertex"});
  EXPECT_EQ(s.triangles, icosahedron().triangles);
}

TEST(Repair, NonFiniteCoordinatesAndBadIndicesAreRefused) {
  TriangleSoup s = icosahedron();
  s.positions[3].z = std::numeric_limits<double>::quiet_NaN();
  s.positions[5].x = std::numeric_limits<double>::infinity();
  try {
    repair(s);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "2 vertices with non-finite coordinates (first: vertex 3); not repairable");
  }
  TriangleSoup t = icosahedron();
  t.triangles[6][0] = 99;
  try {
    repair(t);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "1 out-of-range vertex index (first: face 6); not repairable");
  }
  EXPECT_EQ(t.triangles[6][0], 99u);  // untouched
}

TEST(Repair, EveryKindOfDefectAtOnce) {
  std::mt19937 rng(99);
  TriangleSoup s = subdivided_sphere(2);
  // One of each repairable kind, side by side as disjoint copies of the sphere.
  double x = 0;
  for (const test::InjectedSoup& inj : test::injected_soups(subdivided_sphere(2), 2, rng)) {
    if (!inj.repairable) continue;
    append(s, inj.soup, {x += 10, 0, 0});
  }
  const TriangleSoup input = s;
  const Changes c = repaired(s);
  for (const auto& line : c) std::cout << "  " << line << "\n";
  EXPECT_EQ(c.size(), 8u);  // every kind of line once (split and cut counted once each)
  expect_repaired(input, s);
}

// A Moebius strip of n quads: no consistent orientation exists, so repair must cut it.
TriangleSoup moebius_strip(int n) {
  TriangleSoup s;
  const double pi = std::acos(-1.0);
  for (int i = 0; i < n; ++i) {
    const double u = 2 * pi * i / n;
    for (double w : {0.5, -0.5}) {
      const double r = 2 + w * std::cos(u / 2);
      s.positions.push_back({r * std::cos(u), r * std::sin(u), w * std::sin(u / 2)});
    }
  }
  auto top = [](int i) { return Index(2 * i); };
  auto bottom = [](int i) { return Index(2 * i + 1); };
  for (int i = 0; i + 1 < n; ++i) {
    s.triangles.push_back({top(i), bottom(i), bottom(i + 1)});
    s.triangles.push_back({top(i), bottom(i + 1), top(i + 1)});
  }
  // The twist: past u = 2 pi the top edge continues as the bottom one.
  s.triangles.push_back({top(n - 1), bottom(n - 1), top(0)});
  s.triangles.push_back({top(n - 1), top(0), bottom(0)});
  return s;
}

TEST(Repair, MoebiusStripIsCutIntoAnOrientableStrip) {
  for (int n : {5, 8, 13}) {
    TriangleSoup s = moebius_strip(n);
    const ValidationReport before = validate(s);
    ASSERT_NE(before.find(Defect::InconsistentOrientation), nullptr);
    EXPECT_EQ(before.find(Defect::InconsistentOrientation)->count, 1u);
    const TriangleSoup input = s;
    const Changes c = repaired(s);
    EXPECT_FALSE(c.empty());
    expect_repaired(input, s);
  }
}

TEST(Repair, ProjectivePlaneIsCutIntoAnOrientableSurface) {
  // The 6-vertex real projective plane (hemi-icosahedron): closed, edge-manifold, every
  // vertex a single fan, and not orientable. Generic positions (no collinear triple).
  TriangleSoup s;
  s.positions = {{0, 0, 3}, {2, 0.1, 1}, {0.7, 1.9, 1.2}, {-1.6, 1.1, 0.9}, {-1.5, -1.3, 1.1}, {0.6, -1.8, 0.8}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {0, 5, 1},
                 {1, 2, 4}, {2, 3, 5}, {3, 4, 1}, {4, 5, 2}, {5, 1, 3}};
  const ValidationReport before = validate(s);
  EXPECT_EQ(before.find(Defect::NonManifoldEdge), nullptr);
  EXPECT_EQ(before.find(Defect::NonManifoldVertex), nullptr);
  ASSERT_NE(before.find(Defect::InconsistentOrientation), nullptr);
  const TriangleSoup input = s;
  EXPECT_FALSE(repaired(s).empty());
  expect_repaired(input, s);
}

TEST(Repair, ManyRandomFlipsAreUndoneExactly) {
  std::mt19937 rng(4242);
  for (int trial = 0; trial < 20; ++trial) {
    TriangleSoup s = subdivided_sphere(2);
    std::size_t flipped = 0;
    const double p = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    for (Triangle& t : s.triangles)
      if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < p) test::flip(t), ++flipped;
    const std::size_t n = s.triangles.size();
    const TriangleSoup input = s;
    const Changes c = repaired(s);
    // The consistent orientation nearest the input differs from it in the flipped faces
    // or in the others, whichever are fewer; if it is the inward one, the whole sphere
    // is flipped outward on top.
    Changes want;
    const std::size_t fewer = std::min(flipped, n - flipped);
    if (fewer) want.push_back("reoriented " + std::to_string(fewer) + (fewer == 1 ? " face" : " faces"));
    if (flipped > n - flipped) want.push_back("flipped 1 inward component (320 faces)");
    if (2 * flipped == n) {  // a tie: either orientation is nearest; say which was taken
      ASSERT_FALSE(c.empty());
      EXPECT_EQ(c[0], want[0]);
    } else {
      EXPECT_EQ(c, want) << "flipped " << flipped;
    }
    EXPECT_TRUE(same_faces(s, subdivided_sphere(2)));
    expect_repaired(input, s);
  }
}

// Wild soups: random triangles on a few vertices (every defect at once, edges with many
// faces, tangled fans). Repair must still give a valid, buildable soup.
TEST(Repair, RandomTangledSoupsBecomeValid) {
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    // Odd trials sparse (many boundaries), even ones dense (many faces per edge).
    const Index nv = 4 + Index(rng() % (trial % 2 ? 30 : 8));
    const std::size_t nf = 1 + rng() % (trial % 2 ? 80 : 200);
    TriangleSoup s;
    std::uniform_int_distribution<int> coord(-8, 8);  // small integers: many exactly collinear triples
    for (Index v = 0; v < nv; ++v) s.positions.push_back({double(coord(rng)), double(coord(rng)), double(coord(rng))});
    for (std::size_t f = 0; f < nf; ++f)
      s.triangles.push_back({Index(rng() % nv), Index(rng() % nv), Index(rng() % nv)});
    const TriangleSoup input = s;
    repair(s);
    expect_repaired(input, s);
  }
}

class RepairInjected : public ::testing::TestWithParam<int> {};

// k = 1..6 defects of each kind into a subdivided sphere, 8 seeds: the report is exact,
// the result valid and buildable.
TEST_P(RepairInjected, EveryRepairedSoupIsValid) {
  std::mt19937 rng(777 + GetParam());
  const TriangleSoup base = subdivided_sphere(2);
  for (std::size_t k = 1; k <= 6; ++k) {
    for (const test::InjectedSoup& x : test::injected_soups(base, k, rng)) {
      SCOPED_TRACE(x.kind + ", seed " + std::to_string(GetParam()) + ", k = " + std::to_string(k));
      TriangleSoup s = x.soup;
      if (!x.repairable) {
        EXPECT_THROW(repair(s), InputError);
        continue;
      }
      EXPECT_EQ(repaired(s), x.repair_changes);
      expect_repaired(x.soup, s);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RepairInjected, ::testing::Range(0, 8));

// --- every shared mesh --------------------------------------------------------------------

TEST(RepairSharedMeshes, EveryMeshBecomesValidAndBuildable) {
  GG_REQUIRE_SHARED_MESHES();
  for (const auto& p : test::shared_mesh_files()) {
    SCOPED_TRACE(p.filename().string());
    TriangleSoup s = import_mesh(p).soup;
    weld_vertices(s, 0);
    const TriangleSoup input = s;
    const ValidationReport before = validate(s);
    const Changes c = repaired(s);
    for (const auto& line : c) std::cout << "  " << p.filename().string() << ": " << line << "\n";
    // Nothing to repair, nothing changed.
    if (before.findings.empty()) {
      EXPECT_EQ(c, Changes{});
      EXPECT_EQ(s.triangles, input.triangles);
    }
    expect_repaired(input, s);
  }
}

TEST(RepairSharedMeshes, ReportsOfTheKnownDefects) {
  GG_REQUIRE_SHARED_MESHES();
  auto changes = [](const char* name) {
    TriangleSoup s = import_mesh(test::shared_meshes_dir() / name).soup;
    weld_vertices(s, 0);
    return repair(s).changes;
  };
  auto has = [](const Changes& c, const std::string& line) { return std::find(c.begin(), c.end(), line) != c.end(); };
  EXPECT_EQ(changes("cow.obj"), Changes{"split 1 non-manifold vertex into 2"});
  EXPECT_EQ(changes("bunny.ply"), Changes{"removed 1113 unreferenced vertices"});
  EXPECT_EQ(changes("horse.ply"), Changes{"flipped 1 inward component (96966 faces)"});
  const Changes ogre = changes("ogre.obj");
  EXPECT_TRUE(has(ogre, "removed 4 zero-area faces")) << ::testing::PrintToString(ogre);
  const Changes bunny2 = changes("bunny-trimesh.ply");
  EXPECT_TRUE(has(bunny2, "removed 87 duplicate faces")) << ::testing::PrintToString(bunny2);
  const Changes beetle = changes("beetle.obj");
  EXPECT_TRUE(has(beetle, "cut 47 non-manifold edges apart")) << ::testing::PrintToString(beetle);
}

}  // namespace
}  // namespace gg
