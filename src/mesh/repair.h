// Repair of a soup that validation refused (CGAL Polygon_mesh_processing inside the
// .cpp only). Drops unreferenced vertices, faces with a repeated vertex, zero-area and
// duplicate faces; splits non-manifold edges and vertices; orients consistently, and
// outward on closed components. Non-finite coordinates and bad indices are not
// repairable (InputError, soup untouched). The result has no validate() finding at all
// and builds as a HalfedgeMesh; repair is idempotent.
//
// Decisions (details in repair.cpp):
//   - Kept vertices never move, and no vertices are merged: welding is weld_vertices()'s
//     job, done before validation (CGAL's repair_polygon_soup is not used: it merges
//     equal points). Vertices are only added (copies at the same position, for splits)
//     and removed (unreferenced, renumbered in order).
//   - Zero-area means is_zero_area (validate.h: collinear, or an area that underflows);
//     of faces with one vertex set the first in file order is kept.
//   - Splitting and consistent orientation: CGAL orient_polygon_soup. Then each
//     component takes the outward orientation if closed, else the orientation agreeing
//     with most of its input faces.
//   - Report lines, in this order, each only if nonzero: "removed N faces with a
//     repeated vertex", "removed N zero-area faces", "removed N duplicate faces", "cut N
//     non-manifold edges apart", "split N non-manifold vertices into M" (N vertices that
//     got copies, M = N + copies; endpoints of cut edges included), "reoriented N faces"
//     (made consistent with their component), "flipped N inward components (F faces)",
//     "removed N unreferenced vertices" (including those orphaned by removed faces).
#pragma once

#include <string>
#include <vector>

#include "core/soup.h"

namespace gg {

struct RepairReport {
  std::vector<std::string> changes;  // human-readable, one line per kind of change
  bool changed() const { return !changes.empty(); }
};

RepairReport repair(TriangleSoup& soup);

}  // namespace gg
