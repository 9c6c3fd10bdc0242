// What the curvature reports (the program's `curvature`, the Python module, the 3D view)
// say about a per-vertex K beside the arrays: its range over the mesh's used vertices, the
// total area, and the symmetric range of the diverging colour map.
#pragma once

#include <vector>

#include "geometry/curvature.h"
#include "mesh/halfedge_mesh.h"

namespace gg {

struct CurvatureSummary {
  double K_min = 0, K_max = 0;  // over non-isolated vertices (0, 0 if there are none)
  double total_area = 0;        // sum of the face areas
};
CurvatureSummary summarize_curvature(const HalfedgeMesh& mesh, const Curvature& curvature);

// The symmetric colour range of a per-vertex K: the 98th percentile of |K| over
// non-isolated vertices, so that a few spikes (sharp CAD corners, scan noise) do not wash
// the rest out to white; the largest |K| if that percentile is 0; 0 without vertices.
double symmetric_colour_range(const HalfedgeMesh& mesh, const std::vector<double>& k);

}  // namespace gg
