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
  // The corner halfedges on edge e are corners[offsets[e] .. offsets[e+1]). Corner
  // halfedge 3f+i runs from triangles[f][i] to triangles[f][(i+1)%3]. Edges are ordered
  // by (smaller end, larger end), corners on an edge by halfedge index. (No array of
  // each edge's ends: ends() reads them from the edge's first corner, which saved 8
  // bytes per edge at the load's peak, 123 MB at 10M faces.)
  std::vector<Index> offsets;
  std::vector<Index> corners;
  // Edge of each corner halfedge 3f+i.
  std::vector<Index> corner_edge;

  Index num_edges() const { return offsets.empty() ? 0 : static_cast<Index>(offsets.size() - 1); }
  Index valence(Index e) const { return offsets[e + 1] - offsets[e]; }
  // Edge e's ends, smaller first, in the soup the table was built from.
  std::array<Index, 2> ends(const TriangleSoup& soup, Index e) const;

  static EdgeTable build(const TriangleSoup& soup);
};

// Tail and head vertex of corner halfedge h = 3f+i.
inline Index corner_tail(const TriangleSoup& s, Index h) { return s.triangles[h / 3][h % 3]; }
inline Index corner_head(const TriangleSoup& s, Index h) { return s.triangles[h / 3][(h % 3 + 1) % 3]; }

inline std::array<Index, 2> EdgeTable::ends(const TriangleSoup& soup, Index e) const {
  const Index c = corners[offsets[e]];
  const Index a = corner_tail(soup, c), b = corner_head(soup, c);
  return a < b ? std::array<Index, 2>{a, b} : std::array<Index, 2>{b, a};
}

}  // namespace gg
