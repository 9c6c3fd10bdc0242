// Undirected edges of a triangle soup and the face corners incident to each, built in
// linear time (counting sort by the smaller endpoint). Both validation (which needs to
// see non-manifold and mis-oriented edges) and the halfedge build (which needs twins)
// stand on it. Requires indices in range; tolerates anything else.
#pragma once

#include <array>
#include <vector>

#include "core/soup.h"

namespace gg {

struct EdgeTable {
  // Edge e joins vertices ends[e][0] <= ends[e][1].
  std::vector<std::array<Index, 2>> ends;
  // The corner halfedges on edge e are corners[offsets[e] .. offsets[e+1]). Corner
  // halfedge 3f+i runs from triangles[f][i] to triangles[f][(i+1)%3].
  std::vector<Index> offsets;
  std::vector<Index> corners;
  // Edge of each corner halfedge 3f+i.
  std::vector<Index> corner_edge;

  Index num_edges() const { return static_cast<Index>(ends.size()); }
  Index valence(Index e) const { return offsets[e + 1] - offsets[e]; }

  static EdgeTable build(const TriangleSoup& soup);
};

// Tail and head vertex of corner halfedge h = 3f+i.
inline Index corner_tail(const TriangleSoup& s, Index h) { return s.triangles[h / 3][h % 3]; }
inline Index corner_head(const TriangleSoup& s, Index h) { return s.triangles[h / 3][(h % 3 + 1) % 3]; }

}  // namespace gg
