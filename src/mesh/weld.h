// Welding of duplicated vertices (STL stores every corner separately). Our own hashed
// pass: linear time, not assimp's JoinIdenticalVertices (60x slower at 1.3M faces).
// Exact mode: one pass over a flat open-addressing table keyed on the coordinates' bits.
// Tolerance mode: the exact pass first, then a uniform grid of cell size 2 * tolerance
// (8 cells searched per vertex) over the distinct positions.
#pragma once

#include <cstddef>

#include "core/soup.h"

namespace gg {

struct WeldResult {
  std::size_t vertices_before = 0;
  std::size_t vertices_after = 0;
  std::size_t merged() const { return vertices_before - vertices_after; }
};

// tolerance == 0: vertices with bit-identical coordinates are merged (+0.0 and -0.0 are
// the same position). tolerance > 0: vertices closer than `tolerance` (Euclidean) are
// merged into the first of them in file order (clusters are formed greedily in that
// order, so the result is deterministic). Non-finite positions are never merged.
// Vertex order is kept (first occurrence); triangles are renumbered. Faces that become
// degenerate are left for validation to report.
WeldResult weld_vertices(TriangleSoup& soup, double tolerance = 0.0);

}  // namespace gg
