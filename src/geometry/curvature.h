// Discrete Gaussian curvature, docs/model.md section 3: corner angles, angle defect at
// interior vertices, boundary turning at boundary vertices (kept apart from curvature),
// vertex areas (barycentric or mixed Voronoi), the curvature density K_v = Theta_v / A_v
// and the discrete Gauss-Bonnet balance per connected component.
//
// Computed face by face (one pass over the flat triangle array, scattered into vertex
// sums), never by a per-vertex traversal. The angle sum at a vertex is the argument of
// the product of its corners' unit complex numbers (docs/model.md section 9) with the winding
// counted exactly, so a nearly flat vertex's defect comes out without cancellation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mesh/halfedge_mesh.h"

namespace gg {

class Surface;

// How the area of a vertex is measured (docs/model.md section 3).
enum class VertexAreaKind {
  barycentric,  // A_v = sum over incident faces of A_f / 3 (default)
  voronoi,      // mixed Voronoi area, Meyer, Desbrun, Schroeder, Barr 2003
};
// "barycentric" | "voronoi"; anything else is a UsageError.
VertexAreaKind parse_vertex_area_kind(const std::string& name);
const char* to_string(VertexAreaKind kind);

// The corner angle theta_i^f of every corner h = 3f + i (docs/model.md section 3), flat, 3F.
// Accurate to a few ulps relative for angles near 0 and near pi alike: the sine part is
// |n_f| taken from the best-conditioned corner (error-free cross product for needles),
// the cosine part the corner's own dot product.
std::vector<double> corner_angles(const HalfedgeMesh& mesh);

// Discrete Gauss-Bonnet balance of one connected component or of the whole mesh,
// docs/model.md section 3: sum_interior Theta_v + sum_boundary kappa_v = 2 pi chi.
struct GaussBonnet {
  double sum_angle_defect = 0;      // sum of Theta_v over interior vertices
  double sum_boundary_turning = 0;  // sum of kappa_v over boundary vertices
  long euler_characteristic = 0;    // chi = V - E + F (isolated vertices excluded)
  double two_pi_chi = 0;
  double residual = 0;              // sum_angle_defect + sum_boundary_turning - two_pi_chi
};

// Everything per vertex is a flat array of num_vertices(); isolated vertices (no face)
// have zero angle sum, defect, turning, area and K and belong to no component.
struct Curvature {
  VertexAreaKind area_kind = VertexAreaKind::barycentric;
  std::vector<std::uint8_t> boundary;     // 1 at boundary vertices
  std::vector<double> angle_sum;          // sum_f theta_v^f
  std::vector<double> angle_defect;       // Theta_v = 2 pi - angle_sum at interior vertices, else 0
  std::vector<double> boundary_turning;   // kappa_v = pi - angle_sum at boundary vertices, else 0
  std::vector<double> face_area;          // A_f, per face
  std::vector<double> vertex_area;        // A_v of the chosen kind
  // K_v = Theta_v / A_v at interior vertices (0 if A_v = 0); at boundary vertices the
  // area-weighted mean K of the interior neighbours, sum Theta_u / sum A_u (0 if none).
  std::vector<double> curvature_density;
  std::vector<Index> vertex_component;    // face component of each vertex (kInvalidIndex if isolated)
  std::vector<GaussBonnet> components;    // per face component, numbered as gg::face_components
  GaussBonnet total;                      // over the whole mesh
};

struct CurvatureOptions {
  VertexAreaKind area = VertexAreaKind::barycentric;
};

Curvature compute_curvature(const HalfedgeMesh& mesh, const CurvatureOptions& options = {});

// Only the angle defect / turning, angle sums and barycentric areas (the hot part of
// compute_curvature, no components or K): what the benchmark times and the field models
// need. Output arrays are resized to the mesh.
struct AngleDefectAndArea {
  std::vector<std::uint8_t> boundary;
  std::vector<double> angle_sum;
  std::vector<double> angle_defect;      // 2 pi - sum (interior), 0 elsewhere
  std::vector<double> boundary_turning;  // pi - sum (boundary), 0 elsewhere
  std::vector<double> face_area;
  std::vector<double> barycentric_area;
};
void compute_angle_defect_and_area(const HalfedgeMesh& mesh, AngleDefectAndArea& out);

// Mixed Voronoi vertex areas (Meyer et al. 2003): cotangent Voronoi area in non-obtuse
// faces; in an obtuse face the obtuse corner gets A_f / 2, the other two A_f / 4. They
// add up to the total area exactly (up to rounding).
std::vector<double> mixed_voronoi_areas(const HalfedgeMesh& mesh);

// The extrapolated K at boundary vertices (docs/model.md section 3): for each boundary
// vertex, sum of Theta_u over interior neighbours u divided by the sum of their A_u
// (0 if it has none); interior entries are Theta_v / A_v (0 if A_v = 0).
std::vector<double> curvature_density(const HalfedgeMesh& mesh, const std::vector<std::uint8_t>& boundary,
                                      const std::vector<double>& angle_defect,
                                      const std::vector<double>& vertex_area);

// Per-vertex comparison with the exact Gaussian curvature at each vertex's closest point
// on an analytic surface.
struct CurvatureError {
  std::vector<double> exact;  // K at the closest point (0 at isolated vertices)
  std::vector<double> error;  // K_v - exact (0 at isolated vertices)
  double max = 0;             // max |error| over non-isolated vertices
  // Area-weighted RMS: sqrt(sum A_v error_v^2 / sum A_v) over non-isolated vertices.
  double l2 = 0;
};
CurvatureError compare_with_surface(const HalfedgeMesh& mesh, const Curvature& curvature,
                                    const Surface& surface);

}  // namespace gg
