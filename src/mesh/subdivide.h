// Midpoint (1:4) subdivision that remembers where every new vertex sits on the original
// mesh: each face of the result lies inside one face of the base mesh (its parent), and
// each of its corners has barycentric coordinates in that parent. A refinement study of a
// mesh file (studies/converge.h) places the vertices on the reconstructed surface through
// these charts, so every level samples the same surface.
#pragma once

#include <array>
#include <vector>

#include "core/soup.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

struct SubdividedMesh {
  TriangleSoup soup;  // positions: flat, on the base mesh (the caller may move them)
  std::vector<Index> parent;  // per face: the base face it lies in
  // per face corner (3 f + i): barycentric (b1, b2) of the corner in parent[f]
  std::vector<std::array<double, 2>> corner_chart;
  // per vertex: one chart (face of the base mesh, b1, b2) of it
  std::vector<Index> vertex_parent;
  std::vector<std::array<double, 2>> vertex_chart;
};

// The base mesh itself as level 0 (every face its own parent).
SubdividedMesh subdivision_level_zero(const HalfedgeMesh& base);
// One more 1:4 split of `level` (a mesh built from level.soup must be manifold, as it is
// when the base is): each edge gets its midpoint, each face four children; vertices keep
// their numbers, new ones follow in edge order.
SubdividedMesh subdivide_once(const SubdividedMesh& level);

}  // namespace gg
