// Connectivity invariants of HalfedgeMesh, checked on generated soups of every kind
// (closed, with boundary, several components, genus > 0) and on the shared meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "core/error.h"
#include "mesh/edge_table.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "mesh/mesh_info.h"
#include "support/defect_soups.h"
#include "support/test_support.h"

namespace gg {
namespace {

// A structured grid of nu x nv quads, each split by the same diagonal; optionally
// periodic in u and/or v (periodic in both: a torus, genus 1).
TriangleSoup grid(int nu, int nv, bool wrap_u, bool wrap_v) {
  TriangleSoup s;
  const int cu = wrap_u ? nu : nu + 1, cv = wrap_v ? nv : nv + 1;
  for (int j = 0; j < cv; ++j)
    for (int i = 0; i < cu; ++i) s.positions.push_back({double(i), double(j), 0.0});
  auto id = [&](int i, int j) { return Index((j % cv) * cu + (i % cu)); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

TriangleSoup tetrahedron() {
  TriangleSoup s;
  s.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  return s;
}

using test::concat;

// Shuffle face order and rotate each face's corners: connectivity must not care.
TriangleSoup shuffled(TriangleSoup s, unsigned seed) {
  std::mt19937 rng(seed);
  for (std::size_t i = s.triangles.size(); i > 1; --i) std::swap(s.triangles[i - 1], s.triangles[rng() % i]);
  for (auto& t : s.triangles) {
    const int r = int(rng() % 3);
    t = {t[r], t[(r + 1) % 3], t[(r + 2) % 3]};
  }
  return s;
}

// Every invariant a halfedge structure must satisfy, checked against the soup it was
// built from (an independent view: directed edges counted in a std::map).
void check_invariants(const HalfedgeMesh& m, const TriangleSoup& soup) {
  ASSERT_EQ(m.num_faces(), soup.triangles.size());
  std::map<std::pair<Index, Index>, int> directed;
  for (const auto& t : soup.triangles)
    for (int i = 0; i < 3; ++i) directed[{t[i], t[(i + 1) % 3]}]++;
  std::size_t boundary = 0;
  std::set<std::pair<Index, Index>> undirected;
  for (auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
    if (!directed.count({e.second, e.first})) ++boundary;
  }
  EXPECT_EQ(m.num_edges(), undirected.size());
  EXPECT_EQ(m.num_boundary_halfedges(), boundary);
  // The edge numbering, built on first use: the e-th edge in (smaller end, larger end)
  // order (the std::set's order), its halfedge the lowest interior one on it, and the
  // numbers EdgeTable::build gives (what the mesh stored before it was made lazy).
  const EdgeIndex& x = m.edge_index();
  ASSERT_TRUE(m.has_edge_index());
  ASSERT_EQ(x.edge_halfedge.size(), undirected.size());
  ASSERT_EQ(x.edge_of_halfedge.size(), m.num_halfedges());
  {
    Index e = 0;
    for (const auto& [a, b] : undirected) {
      const Index h = x.edge_halfedge[e];
      ASSERT_LT(h, m.num_interior_halfedges());
      EXPECT_EQ(std::min(m.tail(h), m.head(h)), a) << "edge " << e;
      EXPECT_EQ(std::max(m.tail(h), m.head(h)), b) << "edge " << e;
      const Index t = m.twin(h);
      EXPECT_TRUE(m.is_boundary_halfedge(t) || t > h) << "edge " << e << ": not its lowest halfedge";
      EXPECT_EQ(x.edge_of_halfedge[h], e);
      EXPECT_EQ(x.edge_of_halfedge[t], e);
      ++e;
    }
    const EdgeTable table = EdgeTable::build(soup);
    ASSERT_EQ(table.num_edges(), m.num_edges());
    for (Index k = 0; k < table.num_edges(); ++k) EXPECT_EQ(m.edge_halfedge(k), table.corners[table.offsets[k]]);
    for (Index h = 0; h < m.num_interior_halfedges(); ++h) EXPECT_EQ(m.edge(h), table.corner_edge[h]);
  }

  for (Index h = 0; h < m.num_halfedges(); ++h) {
    ASSERT_LT(m.twin(h), m.num_halfedges());
    EXPECT_EQ(m.twin(m.twin(h)), h);
    EXPECT_NE(m.twin(h), h);
    EXPECT_EQ(m.prev(m.next(h)), h);
    EXPECT_EQ(m.next(m.prev(h)), h);
    EXPECT_EQ(m.tail(m.next(h)), m.head(h));
    EXPECT_EQ(m.edge(h), m.edge(m.twin(h)));
    EXPECT_FALSE(m.is_boundary_halfedge(h) && m.is_boundary_halfedge(m.twin(h)));
    if (!m.is_boundary_halfedge(h)) {
      const Triangle& t = soup.triangles[h / 3];
      EXPECT_EQ(m.tail(h), t[h % 3]);
      EXPECT_EQ(m.head(h), t[(h % 3 + 1) % 3]);
      EXPECT_EQ(m.face(m.next(m.next(m.next(h)))), m.face(h));
    }
  }
  // Each vertex's fan visits each of its corners exactly once.
  std::vector<int> corners(m.num_vertices(), 0);
  for (const auto& t : soup.triangles)
    for (Index v : t) ++corners[v];
  for (Index v = 0; v < m.num_vertices(); ++v) {
    int seen = 0;
    m.for_each_outgoing(v, [&](Index h) {
      EXPECT_EQ(m.tail(h), v);
      ++seen;
    });
    EXPECT_EQ(seen, corners[v]) << "vertex " << v;
    EXPECT_EQ(m.is_isolated_vertex(v), corners[v] == 0);
  }
}

// mesh_extent: the same values as mesh_info's, bit for bit, but the mean (summed in
// halfedge order, not edge order: 1e-12 relative bounds the two roundings, each within
// n eps of the exact sum for n < 1e4 edges); the box and the shortest and longest edges
// also from the triangles directly (min and max are exact in any order), the mean to
// 1e-12 (another summation order). mesh_extent builds no edge index.
void check_extent(const HalfedgeMesh& m) {
  const bool had_index = m.has_edge_index();
  const MeshExtent x = mesh_extent(m);
  EXPECT_EQ(m.has_edge_index(), had_index) << "mesh_extent built the edge index";
  const MeshInfo info = mesh_info(m);
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(bits(x.bbox_min[k]), bits(info.bbox_min[k]));
    EXPECT_EQ(bits(x.bbox_max[k]), bits(info.bbox_max[k]));
  }
  EXPECT_EQ(bits(x.min_edge_length), bits(info.min_edge_length));
  EXPECT_NEAR(x.mean_edge_length, info.mean_edge_length, 1e-12 * info.mean_edge_length);
  EXPECT_EQ(bits(x.max_edge_length), bits(info.max_edge_length));
  if (m.num_faces() == 0) return;
  Vec3 lo = m.position(m.triangle(0)[0]), hi = lo;
  double shortest = std::numeric_limits<double>::infinity(), longest = 0, sum = 0;
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = m.position(t[i]);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
      const double len = norm(m.position(t[(i + 1) % 3]) - p);
      shortest = std::min(shortest, len);
      longest = std::max(longest, len);
      // Each interior edge is seen from its two faces, a boundary edge from one.
      sum += m.is_boundary_halfedge(m.twin(HalfedgeMesh::halfedge(f, i))) ? len : 0.5 * len;
    }
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(x.bbox_min[k], lo[k]);
    EXPECT_EQ(x.bbox_max[k], hi[k]);
  }
  EXPECT_EQ(x.min_edge_length, shortest);
  EXPECT_EQ(x.max_edge_length, longest);
  EXPECT_NEAR(x.mean_edge_length, sum / m.num_edges(), 1e-12 * x.mean_edge_length);
}

struct Case {
  const char* name;
  TriangleSoup soup;
  long chi;
  Index components, boundary_loops;
  long genus;
};

std::vector<Case> cases() {
  return {
      {"tetrahedron", tetrahedron(), 2, 1, 0, 0},
      {"open grid", grid(7, 5, false, false), 1, 1, 1, 0},
      {"cylinder grid", grid(8, 4, true, false), 0, 1, 2, 0},
      {"torus grid", grid(9, 6, true, true), 0, 1, 0, 1},
      {"two components", concat(tetrahedron(), grid(3, 3, false, false)), 3, 2, 1, 0},
      {"two tori", concat(grid(5, 4, true, true), grid(6, 3, true, true)), 0, 2, 0, 2},
  };
}

TEST(HalfedgeMesh, InvariantsAndTopologyOnGeneratedSoups) {
  for (const auto& c : cases()) {
    for (unsigned seed : {0u, 1u, 2u, 3u}) {
      SCOPED_TRACE(std::string(c.name) + " seed " + std::to_string(seed));
      const TriangleSoup s = seed == 0 ? c.soup : shuffled(c.soup, seed);
      const HalfedgeMesh m = HalfedgeMesh::build(s);
      EXPECT_FALSE(m.has_edge_index());  // built on first use only
      check_extent(m);
      check_invariants(m, s);
      const MeshInfo info = mesh_info(m);
      EXPECT_EQ(info.euler_characteristic, c.chi);
      EXPECT_EQ(info.components.size(), c.components);
      EXPECT_EQ(info.boundary_loops, c.boundary_loops);
      EXPECT_EQ(info.genus, c.genus);
      EXPECT_EQ(info.closed, c.boundary_loops == 0);
    }
  }
}

// The lazy edge index under concurrent first use, copies and moves: every thread sees the
// one index (the same array), a copy of a mesh carries its own equal copy (or none, if
// none was built: then it builds the same one), a move takes it.
TEST(HalfedgeMesh, EdgeIndexIsBuiltOnceAndTravelsWithTheMesh) {
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.name);
    const HalfedgeMesh m = HalfedgeMesh::build(c.soup);
    const HalfedgeMesh unbuilt_copy = m;
    std::vector<const EdgeIndex*> seen(8, nullptr);
    {
      std::vector<std::thread> threads;
      for (std::size_t i = 0; i < seen.size(); ++i) threads.emplace_back([&, i] { seen[i] = &m.edge_index(); });
      for (auto& t : threads) t.join();
    }
    for (const EdgeIndex* p : seen) EXPECT_EQ(p, seen[0]);
    EXPECT_FALSE(unbuilt_copy.has_edge_index());
    EXPECT_EQ(unbuilt_copy.edge_index().edge_halfedge, m.edge_index().edge_halfedge);
    EXPECT_EQ(unbuilt_copy.edge_index().edge_of_halfedge, m.edge_index().edge_of_halfedge);
    HalfedgeMesh copy = m;
    ASSERT_TRUE(copy.has_edge_index());
    EXPECT_NE(&copy.edge_index(), &m.edge_index());
    EXPECT_EQ(copy.edge_index().edge_of_halfedge, m.edge_index().edge_of_halfedge);
    const EdgeIndex* const own = &copy.edge_index();
    HalfedgeMesh moved = std::move(copy);
    EXPECT_EQ(&moved.edge_index(), own);
    HalfedgeMesh assigned;
    assigned = moved;
    EXPECT_EQ(assigned.edge_index().edge_halfedge, m.edge_index().edge_halfedge);
    assigned = std::move(moved);
    EXPECT_EQ(&assigned.edge_index(), own);
  }
}

TEST(HalfedgeMesh, BoundaryLoopsFollowTheBoundary) {
  const HalfedgeMesh m = HalfedgeMesh::build(grid(6, 4, true, false));
  const auto loops = boundary_loops(m);
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& loop : loops) {
    EXPECT_EQ(loop.size(), 6u);
    for (std::size_t i = 0; i < loop.size(); ++i) {
      EXPECT_TRUE(m.is_boundary_halfedge(loop[i]));
      EXPECT_EQ(m.head(loop[i]), m.tail(loop[(i + 1) % loop.size()]));
    }
  }
  // The boundary vertex's halfedge is the clockwise-most: its twin is on the boundary.
  // Rows 0 and 4 of the 6 x 5 vertex grid are the boundary.
  for (Index v = 0; v < m.num_vertices(); ++v) {
    const bool on_boundary = v < 6 || v >= 24;
    ASSERT_EQ(m.is_boundary_vertex(v), on_boundary) << v;
    if (on_boundary) EXPECT_TRUE(m.is_boundary_halfedge(m.twin(m.vertex_halfedge(v))));
  }
}

TEST(HalfedgeMesh, IsolatedVertexIsKeptOutsideComponents) {
  TriangleSoup s = tetrahedron();
  s.positions.push_back({5, 5, 5});
  const HalfedgeMesh m = HalfedgeMesh::build(s);
  EXPECT_TRUE(m.is_isolated_vertex(4));
  const MeshInfo info = mesh_info(m);
  EXPECT_EQ(info.isolated_vertices, 1u);
  EXPECT_EQ(info.euler_characteristic, 2);
  check_extent(m);  // the isolated vertex (5, 5, 5) is not in the box
}

TEST(HalfedgeMesh, RefusesWhatItCannotRepresent) {
  auto expect_refusal = [](const TriangleSoup& s, const std::string& words) {
    try {
      HalfedgeMesh::build(s);
      ADD_FAILURE() << "accepted a soup that should be refused for: " << words;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  TriangleSoup flipped = tetrahedron();
  std::swap(flipped.triangles[1][0], flipped.triangles[1][1]);
  expect_refusal(flipped, "inconsistent orientation");

  TriangleSoup fin;
  fin.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  expect_refusal(fin, "non-manifold edge");

  // Two triangles touching at one vertex (bow-tie).
  TriangleSoup bow;
  bow.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  bow.triangles = {{0, 1, 2}, {0, 3, 4}};
  expect_refusal(bow, "non-manifold vertex");

  // Two closed tetrahedra sharing one vertex: a bow-tie with no boundary.
  TriangleSoup two = concat(tetrahedron(), tetrahedron());
  for (auto& t : two.triangles)
    for (auto& v : t)
      if (v == 4) v = 0;
  expect_refusal(two, "non-manifold vertex");

  TriangleSoup rep = tetrahedron();
  rep.triangles[0] = {0, 0, 1};
  expect_refusal(rep, "repeats a vertex");

  TriangleSoup oob = tetrahedron();
  oob.triangles[2][1] = 99;
  expect_refusal(oob, "out-of-range");
}

// Shared meshes: the connectivity of every mesh the loader accepts satisfies the
// invariants; topology is compared with the shared README in test_shared_meshes.cpp.
TEST(HalfedgeMesh, InvariantsOnSharedMeshes) {
  GG_REQUIRE_SHARED_MESHES();
  int built = 0;
  for (const auto& path : test::shared_mesh_files()) {
    SCOPED_TRACE(path.filename().string());
    try {
      const LoadedMesh lm = load_mesh(path);
      EXPECT_FALSE(lm.mesh.has_edge_index());  // a load does not build it
      check_extent(lm.mesh);
      check_invariants(lm.mesh, lm.mesh.soup());
      ++built;
    } catch (const InputError&) {
      // Refused meshes are covered by the validation tests.
    }
  }
  EXPECT_GE(built, 8);
}

}  // namespace
}  // namespace gg
