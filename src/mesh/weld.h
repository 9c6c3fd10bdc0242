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

// The exact weld (tolerance 0) of triangles whose corners are stored as float32 triples
// (little-endian), read straight from bytes: what a binary STL holds, welded without
// first widening its 3 corners per face into a soup (at 1.31M faces that soup is 94 MB
// of positions, the welded one 15.7 MB). Face f's corners are the 3 consecutive 12-byte
// triples at `first + f * face_stride`. Appends the distinct positions (widened to
// double, first occurrence kept, -0.0 as read) to out.positions and the renumbered faces
// to out.triangles. The result is the one weld_vertices(soup, 0) gives on the soup of
// the widened corners, bit for bit: float32 bits are equal exactly when their widened
// doubles' are, +0 and -0 are one position, a corner with a NaN or infinite coordinate
// is never merged. Requires 3 * faces < kInvalidIndex.
WeldResult weld_float32_triangles(const char* first, std::size_t faces, std::size_t face_stride, TriangleSoup& out);

}  // namespace gg
